#include "core/common/check.h"

namespace nicobench::internal {

void ThrowInternal(const char* condition, const char* file, int line) {
  std::ostringstream out;
  out << "internal error: " << file << ":" << line << ": failed " << condition;
  throw InternalError(out.str());
}

}  // namespace nicobench::internal
