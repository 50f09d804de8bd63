// Text scene files (OBJ, MTL, MGF): reading one whole, with the loaders' errors, and numbers.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "scenes/scene.h"

namespace hrad {

// Larger text scene files are refused (a file that size is a mistake, or more than memory).
inline constexpr unsigned long long kMaxSceneTextBytes = 4ULL << 30;

// The file's text, a UTF-8 byte-order mark blanked. Throws SceneError at `loc` when it
// cannot be opened or read (`what` names it: "scene file", "included file 'a.mgf'"), is no
// regular file (a device, a pipe) or is over kMaxSceneTextBytes, and at the line of a NUL
// byte (not a text file).
std::string ReadSceneText(const std::string& path, const std::string& what, const SourceLoc& loc);

// `text` as a number if all of it spells one ("1.5abc" does not); may be infinite or NaN.
std::optional<double> ParseNumber(std::string_view text);
// `text` as an int if all of it spells one in range.
std::optional<int> ParseInt(std::string_view text);

}  // namespace hrad
