// The office-floor and office-building built-in scenes: Soda-Hall-like storeys of offices,
// labs and a lecture room along corridors, with flush ceiling lights and (optionally)
// furniture, generated deterministically from a seed; and office-room, one furnished
// office cut from a small floor.
#pragma once

#include <vector>

#include "scenes/builtin.h"
#include "scenes/office_params.h"
#include "scenes/office_sink.h"

namespace hrad {

// The scene for checked parameters (ParseOfficeParams): one storey, or p.floors stacked
// with closed slabs between them. With `geometry`, also the air cells and solids every
// surface bounds, for tests.
Scene MakeOfficeScene(const OfficeParams& p, bool building, OfficeGeometry* geometry = nullptr);

// office-floor, office-building and office-room, for the registry.
std::vector<BuiltinScene> OfficeScenes();

}  // namespace hrad
