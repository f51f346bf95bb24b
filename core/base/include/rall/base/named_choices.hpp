#pragma once
// An enum's values with their names, in one table per enum: the JSON readers read through it
// (JsonObjectReader::read_choice), writers and reports name values through it (name_in), and
// the command line binds options to it.
#include <string>
#include <utility>
#include <vector>

namespace rall::base {

template <typename E>
using NamedChoices = std::vector<std::pair<std::string, E>>;

// The value named `name`, or nullptr when `choices` has no such name.
template <typename E>
const E* value_in(const NamedChoices<E>& choices, const std::string& name) {
  for (const auto& [text, value] : choices)
    if (text == name) return &value;
  return nullptr;
}

// The name `choices` give `value` (every enumerator is listed; the first name otherwise).
template <typename E>
const std::string& name_in(const NamedChoices<E>& choices, E value) {
  for (const auto& [name, v] : choices)
    if (v == value) return name;
  return choices.front().first;
}

}  // namespace rall::base
