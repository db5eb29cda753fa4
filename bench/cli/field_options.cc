#include "bench/cli/field_options.h"

#include "core/common/check.h"

namespace nicobench::cli {

std::string WithOptionName(const std::string& message, std::initializer_list<FieldOption> table) {
  for (const FieldOption& entry : table) {
    const std::size_t n = entry.field.size();
    if (message.size() > n && message.compare(0, n, entry.field) == 0 && message[n] == ':') {
      return std::string(entry.option) + message.substr(n);
    }
  }
  return message;
}

void WithFieldOptions(std::initializer_list<FieldOption> table, const std::function<void()>& body) {
  try {
    body();
  } catch (const InputError& e) {
    throw InputError(WithOptionName(e.what(), table));
  }
}

}  // namespace nicobench::cli
