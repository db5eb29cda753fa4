// Library code names the field it checks in its messages ("workers: expected >= 1, got 0");
// only the command line knows which flag fed that field. A subcommand runs its body through
// WithFieldOptions with its field -> flag table, so the user reads the flag they typed:
//   error: --threads: expected >= 1, got 0
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>

namespace nicobench::cli {

struct FieldOption {
  std::string_view field;   // the name the library uses, e.g. "workers"
  std::string_view option;  // the flag that sets it, e.g. "--threads"
};

// `message` with a leading "<field>:" of `table` replaced by "<option>:"; else unchanged.
std::string WithOptionName(const std::string& message, std::initializer_list<FieldOption> table);

// Runs `body`; an InputError from it is rethrown with WithOptionName applied.
void WithFieldOptions(std::initializer_list<FieldOption> table, const std::function<void()>& body);

}  // namespace nicobench::cli
