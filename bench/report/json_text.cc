#include "bench/report/json_text.h"

#include "core/common/check.h"

namespace nicobench::report {

nlohmann::json ParseJsonText(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // also out_of_range: a number such as 1e400
    std::string what = e.what();
    if (what.rfind("[json.exception.", 0) == 0) {
      const std::size_t end = what.find("] ");
      if (end != std::string::npos) what.erase(0, end + 2);
    }
    throw InputError(source + ": not valid JSON: " + what);
  }
}

}  // namespace nicobench::report
