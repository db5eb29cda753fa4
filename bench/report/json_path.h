// Addressing one value inside a results.json document by a readable path:
//   som.arm.phase_purity                      object keys separated by dots
//   esn.runs[run=R5,context=ctx-no].pra       [k=v,...] picks the one array element whose
//                                             fields k equal v (strings or numbers)
//   throughput[stage=som_bmu,threads=2].value
//   features.selected_names[3]                [n] is an array index
//   /som/arm/phase_purity                     a JSON pointer (RFC 6901) also works
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

namespace nicobench::report {

// Checks the syntax of `path` without a document. @throws InputError naming what is wrong.
void ValidateJsonPath(std::string_view path);

// The value at `path`, or nullptr if some step does not exist (missing key, index out of
// range, no element matches a selector).
// @throws InputError on a syntax error, or when a selector matches several elements.
const nlohmann::json* FindJsonPath(const nlohmann::json& root, std::string_view path);

// The last object key named in `path` ("pra" for "esn.runs[run=R5].pra"), used to pick
// default tolerances by metric name.
std::string JsonPathLeafName(std::string_view path);

}  // namespace nicobench::report
