// DIR/summary.json: per configuration, the runs' medians, speed-ups, the paper's cumulated
// times, counts, cache-hit rates, arena utilisation and the answer's deviation from the
// sequential one (DESIGN.md section 7, "Sweep results").
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/sweep_plan.h"

namespace hrad {

// A configuration's sequential reference: the `sequential` setting of the same scene, solve
// options and extra arguments, order seed 0, the same pinning if there is one. -1 if none.
int SequentialReference(const SweepPlan& plan, int setting);
// The same setting on one thread, or -1.
int OneThreadReference(const SweepPlan& plan, int setting);

// `runs`: run id -> run JSON (a `hrad solve` result plus its "sweep" section), as
// ReadRuns gives them. Failed runs count as failed; missing ones as not yet run.
nlohmann::json SummarizeSweep(const SweepPlan& plan,
                              const std::map<std::string, nlohmann::json>& runs);

// Median of the values (the mean of the middle two for an even count); NaN when empty.
double Median(std::vector<double> values);

}  // namespace hrad
