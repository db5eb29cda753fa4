// Parsing the JSON a user hands nicobench (configs, ESN grids, results and baselines).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace nicobench::report {

// Parses `text`, read from `source` (a file name, for the message).
// @throws InputError "<source>: not valid JSON: <what is wrong, where>" on any syntax error
// and on a number outside double's range (1e400); the library's exception tag
// ("[json.exception.parse_error.101] ") is left out: it names no file and helps no user.
nlohmann::json ParseJsonText(const std::string& text, const std::string& source);

}  // namespace nicobench::report
