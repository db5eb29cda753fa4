#include "core/esn/context.h"

#include <string>

#include "core/common/check.h"
#include "core/common/label_counts.h"

namespace nicobench::esn {

std::string_view ContextName(Context context) {
  return kContextNames[static_cast<std::size_t>(context)];
}

Context ParseContext(std::string_view name, std::string_view where) {
  for (Context c : kAllContexts) {
    if (ContextName(c) == name) return c;
  }
  std::string list;
  for (const char* known : kContextNames) list += (list.empty() ? "" : ", ") + std::string(known);
  NB_THROW_UNLESS(false, where << ": expected one of " << list << ", got '" << name << "'");
  return Context::kNone;
}

bool UsesAction(Context c) { return c != Context::kNone; }
bool UsesDistance(Context c) { return c == Context::kDistance || c == Context::kAll; }
bool UsesContact(Context c) { return c == Context::kAll; }

int ContextExtraDims(Context c) {
  return (UsesAction(c) ? kActionCount : 0) + (UsesDistance(c) ? 1 : 0) + (UsesContact(c) ? 1 : 0);
}

}  // namespace nicobench::esn
