// The Tap action's state machine (see sim/control/action.h for the table of all seven).
#pragma once

#include "sim/control/action_context.h"

namespace nicobench::sim {

// The Tap script for one trial. @pre context.object != nullptr.
ActionScript MakeTapAction(const ActionContext& context);

}  // namespace nicobench::sim
