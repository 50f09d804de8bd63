// Reading scenes from Wavefront OBJ files and the MTL material libraries they name.
#pragma once

#include <string>

#include "scenes/scene.h"

namespace hrad {

// Loads an OBJ file: every polygon face becomes one surface, named "<group>/<k>" (the last
// `g` or `o` name, k counting from 0 within it; "face/<k>" outside any), its vertices in
// file order (counter-clockwise seen from the front). MTL `Kd` is the reflectance and `Ke`
// the emission (W/m^2); a face before any `usemtl` gets the grey material "default"
// (reflectance 0.5). The scene is named by the file's stem. Repaired, each with a warning
// in Scene::warnings (kind in brackets): faces out of plane [non-planar] or crossing
// themselves [self-crossing] triangulated, repeated vertices dropped [repeated-vertex],
// faces without area [degenerate] and faces given twice [duplicate-face] dropped, Kd >= 1
// clamped to 0.999 [reflectance-clamped]. SceneError, located at the file, line and column,
// for a missing file or material library, a malformed statement, a bad vertex index, a
// face of fewer than 3 vertices, and for anything SceneBuilder rejects; `l`, `p`, `vt`,
// `vn`, `s` and other non-geometry statements are ignored.
Scene LoadSceneObj(const std::string& path);

}  // namespace hrad
