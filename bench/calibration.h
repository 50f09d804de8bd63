// A calibration kernel for normalising wall times: fixed work that does not depend on
// hrad's solver code (a change to the solver must not move it), timed in the same run as
// the solves it normalises, so that a slower (shared, throttled, busy) machine slows both.
#pragma once

namespace hrad {

// Seconds one pass of the kernel took: a floating-point part (small dense matrix products
// with divisions and square roots, as the kernel quadrature mixes them) and a memory part
// (2 Mi dependent loads over 4 MiB, as the mesh walks its elements). About 0.05 s on the
// 2-core development VM.
double CalibrationSeconds();

}  // namespace hrad
