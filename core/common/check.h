// Three tiers of checks (after Drake's drake_assert.h):
//   assert(...)                     debug-only, for hot loops;
//   NB_DEMAND(cond)                 always on, for internal invariants (a bug if it fires);
//   NB_THROW_UNLESS(cond, message)  always on, for user input (files, configs, arguments).
// The message of NB_THROW_UNLESS is a stream expression, so callers can write
//   NB_THROW_UNLESS(rows > 0, "som.rows: expected > 0, got " << rows);
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace nicobench {

// Bad input from the user: a file, a config key, a command-line value. The CLI prints
// "error: <what>" and exits 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A broken internal invariant: a bug in nicobench, never the user's fault.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
[[noreturn]] void ThrowInternal(const char* condition, const char* file, int line);
}  // namespace internal

}  // namespace nicobench

#define NB_THROW_UNLESS(condition, message)                    \
  do {                                                         \
    if (!(condition)) {                                        \
      std::ostringstream nb_message_stream_;                   \
      nb_message_stream_ << message;                           \
      throw ::nicobench::InputError(nb_message_stream_.str()); \
    }                                                          \
  } while (false)

#define NB_DEMAND(condition)                                                 \
  do {                                                                       \
    if (!(condition)) {                                                      \
      ::nicobench::internal::ThrowInternal(#condition, __FILE__, __LINE__);  \
    }                                                                        \
  } while (false)
