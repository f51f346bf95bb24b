#include "rall/base/json_reader.hpp"

#include <fstream>
#include <limits>
#include <stdexcept>

#include "rall/base/input_error.hpp"

namespace rall::base {

namespace {

std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "\"" : ", \"") + n + "\"";
  return out;
}

}  // namespace

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw_input_error(path.string(), 0, "cannot open the file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw_input_error(path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& j, std::string source, std::string prefix)
    : j_(j), source_(std::move(source)), prefix_(std::move(prefix)) {
  if (!j.is_object()) {
    const std::string what = prefix_.empty() ? std::string("expected a JSON object")
                                             : "key '" + prefix_.substr(0, prefix_.size() - 1) +
                                                   "': expected a JSON object";
    throw_input_error(source_, 0, what + ", got " + j.dump());
  }
}

void JsonObjectReader::fail(const std::string& key, const std::string& what) const {
  throw_input_error(source_, 0, (key.empty() ? "" : "key '" + prefix_ + key + "': ") + what);
}

const nlohmann::json* JsonObjectReader::find(const std::string& key, Presence presence) {
  seen_.insert(key);
  const auto it = j_.find(key);
  if (it != j_.end()) return &*it;
  if (presence == Presence::kRequired) fail(key, "missing");
  return nullptr;
}

bool JsonObjectReader::read(const std::string& key, double& out, Presence presence) {
  const nlohmann::json* v = find(key, presence);
  if (!v) return false;
  if (!v->is_number()) fail(key, "must be a number, got " + v->dump());
  out = v->get<double>();
  return true;
}

bool JsonObjectReader::read(const std::string& key, int64_t& out, Presence presence) {
  const nlohmann::json* v = find(key, presence);
  if (!v) return false;
  if (v->is_number_unsigned() &&
      v->get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
    fail(key, "must be a whole number in range, got " + v->dump());
  if (!v->is_number_integer()) fail(key, "must be a whole number, got " + v->dump());
  out = v->get<int64_t>();
  return true;
}

bool JsonObjectReader::read(const std::string& key, int& out, Presence presence) {
  int64_t wide = out;
  if (!read(key, wide, presence)) return false;
  if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max())
    fail(key, "must be a whole number in range, got " + std::to_string(wide));
  out = static_cast<int>(wide);
  return true;
}

bool JsonObjectReader::read(const std::string& key, uint64_t& out, Presence presence) {
  const nlohmann::json* v = find(key, presence);
  if (!v) return false;
  // A number built in C++ from a signed integer is signed even when it is not negative.
  if (!v->is_number_integer() || (!v->is_number_unsigned() && v->get<int64_t>() < 0))
    fail(key, "must be a whole number >= 0, got " + v->dump());
  out = v->get<uint64_t>();
  return true;
}

bool JsonObjectReader::read(const std::string& key, bool& out, Presence presence) {
  const nlohmann::json* v = find(key, presence);
  if (!v) return false;
  if (!v->is_boolean()) fail(key, "must be true or false, got " + v->dump());
  out = v->get<bool>();
  return true;
}

bool JsonObjectReader::read(const std::string& key, std::string& out, Presence presence) {
  const nlohmann::json* v = find(key, presence);
  if (!v) return false;
  if (!v->is_string()) fail(key, "must be a string, got " + v->dump());
  out = v->get<std::string>();
  return true;
}

bool JsonObjectReader::read_choice(const std::string& key, std::string& out,
                                   const std::vector<std::string>& allowed, Presence presence) {
  std::string value;
  if (!read(key, value, presence)) return false;
  for (const std::string& a : allowed)
    if (a == value) {
      out = value;
      return true;
    }
  fail(key, "\"" + value + "\" is not one of " + listed(allowed));
}

bool JsonObjectReader::read(const std::string& key, std::vector<double>& out, Presence presence) {
  return read_array(key, 0, out, presence);
}

bool JsonObjectReader::read_numbers(const std::string& key, std::size_t n, std::vector<double>& out,
                                    Presence presence) {
  return read_array(key, n, out, presence);
}

bool JsonObjectReader::read_array(const std::string& key, std::size_t n, std::vector<double>& out,
                                  Presence presence) {
  const nlohmann::json* v = find(key, presence);
  if (!v) return false;
  const std::string expected =
      std::string("must be an array of ") + (n ? std::to_string(n) + " " : "") + "numbers, got ";
  if (!v->is_array() || (n && v->size() != n)) fail(key, expected + v->dump());
  std::vector<double> values;
  for (const nlohmann::json& x : *v) {
    if (!x.is_number()) fail(key, expected + v->dump());
    values.push_back(x.get<double>());
  }
  out = std::move(values);
  return true;
}

const nlohmann::json* JsonObjectReader::child(const std::string& key, Presence presence) {
  return find(key, presence);
}

void JsonObjectReader::accept(const std::vector<std::string>& keys) {
  seen_.insert(keys.begin(), keys.end());
}

void JsonObjectReader::validated(const std::function<void()>& validate) const {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    throw_input_error(source_, 0, e.what());
  }
}

void JsonObjectReader::reject_unknown() const {
  for (const auto& [key, value] : j_.items())
    if (!seen_.count(key)) throw_input_error(source_, 0, "unknown key '" + prefix_ + key + "'");
}

void JsonObjectReader::require_known(const std::set<std::string>& known) const {
  for (const auto& [key, value] : j_.items())
    if (!known.count(key)) throw_input_error(source_, 0, "unknown key '" + prefix_ + key + "'");
}

}  // namespace rall::base
