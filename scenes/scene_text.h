// Reading a text scene file (OBJ, MTL, MGF) whole, with the loaders' errors.
#pragma once

#include <string>

#include "scenes/scene.h"

namespace hrad {

// The file's text, a UTF-8 byte-order mark blanked. Throws SceneError at `loc` when it
// cannot be opened or read (`what` names it: "scene file", "included file 'a.mgf'"), and at
// the line of a NUL byte (not a text file).
std::string ReadSceneText(const std::string& path, const std::string& what, const SourceLoc& loc);

}  // namespace hrad
