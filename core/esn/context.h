// The four ESN input contexts of the paper (Sec. 4.2), cumulative: ctx-no (the BMU vectors
// only), ctx-act (+ the action one-hot), ctx-dst (+ the palm-object distance), ctx-all
// (+ the contact flag). Kept apart from the inputs so readers of results need no Eigen.
#pragma once

#include <array>
#include <string_view>

namespace nicobench::esn {

enum class Context { kNone, kAction, kDistance, kAll };

// The context names, in Context order: the one list every reader and writer uses.
inline constexpr std::array<const char*, 4> kContextNames = {"ctx-no", "ctx-act", "ctx-dst",
                                                             "ctx-all"};
// kContextNames[context].
std::string_view ContextName(Context context);
// @throws InputError naming `where` unless name is one of the four names.
Context ParseContext(std::string_view name, std::string_view where);
inline constexpr Context kAllContexts[] = {Context::kNone, Context::kAction, Context::kDistance,
                                           Context::kAll};
bool UsesAction(Context context);
bool UsesDistance(Context context);
bool UsesContact(Context context);
// Rows the context adds after the BMU vectors: 0, 7, 8, 9.
int ContextExtraDims(Context context);

}  // namespace nicobench::esn
