// Reading scenes from MGF (Materials and Geometry Format, Greg Ward's format for lighting
// simulation) files.
#pragma once

#include <cstddef>
#include <string>

#include "scenes/mgf_primitives.h"
#include "scenes/scene.h"

namespace hrad {

// Includes may nest this deep (which also stops an include cycle).
inline constexpr int kMgfMaxIncludeDepth = 16;

// Loads an MGF file: f (seams cut holes), fh, sph, cyl, cone, ring, torus and prism under
// the xf transforms in effect (-t, -rx, -ry, -rz, -s, -mx, -my, -mz, -i, -a; nested; also
// given with `i`), with materials from m, c, cxy, cct, cspec, cmix, rd and ed. Each face
// (each piece of a curved primitive) is one surface named "<o>/<o>/.../<k>" by the
// enclosing objects ("face/<k>" outside any), facing by the right-hand rule (rings and tori
// by their vertex normal; f ignores vertex normals). Reflectance: the CIE (x, y) colour in
// effect at `rd`, with luminance rd, as linear RGB on the sRGB primaries (equal-energy
// white, so uncoloured is grey). Emission: ed (lm/m^2) / 179 lm/W as W/m^2, coloured the
// same way. Checked but ignored: sides (hrad surfaces are one-sided, so a two-sided MGF
// material reflects on its front only), td, rs, ts, ir. The scene is named by the file's
// stem.
// Repaired, each with a warning in Scene::warnings (kind in brackets): faces with holes,
// out of plane [non-planar] or crossing themselves [self-crossing] triangulated, repeated
// vertices dropped [repeated-vertex], faces without area dropped [degenerate], rd >= 1
// clamped to 0.999 [reflectance-clamped], colours outside the RGB gamut desaturated at equal
// luminance [gamut], ies and unknown entities skipped [skipped-entity], a spectrum without
// visible energy ignored [colour].
// SceneError, located at file, line and column, for a wrong argument count, a bad number,
// an undefined vertex, colour or material, an unbalanced xf, an include that is missing or
// too deep, and for anything SceneBuilder rejects.
Scene LoadSceneMgf(const std::string& path);

// Bounds on what one file can make, so that a runaway xf array fails, located, and does not
// take the machine: copies made by the xf stack in effect, transform copies computed in
// all, surfaces in the scene.
struct MgfLimits {
  size_t max_instances = 100000;
  size_t max_copy_work = 100000000;
  size_t max_surfaces = 5000000;
};
// The same under other bounds (the fuzz target's are lower: a 526-byte file of nested
// `xf -a` arrays makes 20,000 copies of each face, over 10 s under the sanitizers).
Scene LoadSceneMgf(const std::string& path, const MgfLimits& limits);

}  // namespace hrad
