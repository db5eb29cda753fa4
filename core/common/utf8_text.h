// Checking that a text a user hands nicobench is UTF-8 before a parser sees it.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace nicobench {

// The offset of the first byte of `text` that does not start or continue a well-formed UTF-8
// sequence (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF), or of the
// first NUL byte; nullopt when the whole text is well-formed.
// Why: TinyXML 2.6 (urdfdom's parser) skips a multi-byte sequence by its lead byte's length
// without looking at the bytes it skips, so a truncated sequence at the end of the text makes
// it read past the buffer (found by the urdf_loader fuzz target).
std::optional<std::size_t> FirstInvalidUtf8Byte(std::string_view text);

}  // namespace nicobench
