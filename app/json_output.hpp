// Every `--json` output of the front end goes through here: nlohmann-json, keys in insertion
// order, NaN and infinities as null (strict JSON), bytes that are not UTF-8 replaced.
#pragma once

#include <iostream>

#include <nlohmann/json.hpp>

namespace app {

using Json = nlohmann::ordered_json;

inline void print_json(const Json& j, std::ostream& out = std::cout) {
  out << j.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
}

}  // namespace app
