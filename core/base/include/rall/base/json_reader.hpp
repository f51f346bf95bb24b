#pragma once
// The one strict reader of the JSON objects that config and description files hold (model
// configs, odometry, simulator and world parameters, training options, map.json,
// sequence.json): typed reads that refuse a wrong type instead of converting it, unknown keys
// refused by name, and one error style, base::InputError "<source>: key '<key>': <what>"
// ("<source>: unknown key '<key>'" for a key it does not know).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "rall/base/named_choices.hpp"

namespace rall::base {

// Parses a whole file; InputError naming it when it cannot be opened or is not JSON.
nlohmann::json read_json_file(const std::filesystem::path& path);

enum class Presence {
  kOptional,  // a missing key leaves the value as it is
  kRequired,  // a missing key is an error
};

class JsonObjectReader {
 public:
  // `source` names where the object came from (a file); `prefix` the path of a nested object
  // ("icp."), so messages name its keys in full. InputError when `j` is not an object.
  JsonObjectReader(const nlohmann::json& j, std::string source, std::string prefix = "");

  bool has(const std::string& key) const { return j_.contains(key); }

  // Each reads `key` when it is there (and marks it known), and returns whether it was. Numbers
  // must be numbers (not booleans); integers whole and in range; unsigned ones not negative.
  bool read(const std::string& key, double& out, Presence presence = Presence::kOptional);
  bool read(const std::string& key, int& out, Presence presence = Presence::kOptional);
  bool read(const std::string& key, int64_t& out, Presence presence = Presence::kOptional);
  bool read(const std::string& key, uint64_t& out, Presence presence = Presence::kOptional);
  bool read(const std::string& key, bool& out, Presence presence = Presence::kOptional);
  bool read(const std::string& key, std::string& out, Presence presence = Presence::kOptional);
  // A string that must be one of `allowed` (the message lists them).
  bool read_choice(const std::string& key, std::string& out,
                   const std::vector<std::string>& allowed,
                   Presence presence = Presence::kOptional);
  // The same, straight into an enum: `choices` pairs each allowed name with its value.
  template <typename E>
  bool read_choice(const std::string& key, E& out, const NamedChoices<E>& choices,
                   Presence presence = Presence::kOptional) {
    std::vector<std::string> allowed;
    for (const auto& choice : choices) allowed.push_back(choice.first);
    std::string name;
    if (!read_choice(key, name, allowed, presence)) return false;
    out = *value_in(choices, name);  // read_choice refused any other name
    return true;
  }
  // An array of numbers of any length.
  bool read(const std::string& key, std::vector<double>& out,
            Presence presence = Presence::kOptional);
  // An array of exactly `n` numbers.
  bool read_numbers(const std::string& key, std::size_t n, std::vector<double>& out,
                    Presence presence = Presence::kOptional);
  // The value itself (marked known), or null when absent.
  const nlohmann::json* child(const std::string& key, Presence presence = Presence::kOptional);
  // Marks keys known without reading them (read elsewhere, or kept only for people).
  void accept(const std::vector<std::string>& keys);

  // Every key neither read nor accepted is an error naming it.
  void reject_unknown() const;
  // Fails unless every key of the object is one of `known` (for a reader that reads each key
  // conditionally); call before reading.
  void require_known(const std::set<std::string>& known) const;

  // Runs a struct's own validation; its std::invalid_argument becomes this reader's error.
  void validated(const std::function<void()>& validate) const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& source() const { return source_; }

 private:
  const nlohmann::json* find(const std::string& key, Presence presence);
  // n = 0: any length.
  bool read_array(const std::string& key, std::size_t n, std::vector<double>& out,
                  Presence presence);

  const nlohmann::json& j_;
  std::string source_, prefix_;
  std::set<std::string> seen_;
};

}  // namespace rall::base
