// `hrad sweep … --slurm`, `--status` and `--merge`: what a sweep directory holds, what Slurm
// says of the arrays submitted into it, what to submit next. The resume rule is the local
// sweep's: a run with a run JSON is done, or failed (submitted again with --retry-failed);
// a run without one (never submitted, cancelled, lost with its node) runs again.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "bench/slurm_jobs.h"
#include "bench/sweep_plan.h"

namespace hrad {

// One planned run's state, from its run JSON, its attempt record and Slurm.
struct RunStatus {
  // "done", "failed" (the run JSON says so), "running", "pending", "failed-in-slurm"
  // (cancelled, timed out, node lost: no run JSON), "not-submitted", "unknown" (Slurm could
  // not be asked, or an array's job id was never recorded).
  std::string state;
  std::string detail;       // the reason, Slurm's state, the node
  std::string job;          // "<job>_<task>" of the last array that held it, or ""
  std::string slurm_state;  // what Slurm says of that task ("" when it knows nothing)
  std::string log_tail;     // the task's log, when it failed in Slurm
  bool Submittable(bool retry_failed) const {
    return state == "not-submitted" || state == "failed-in-slurm" ||
           (state == "failed" && retry_failed);
  }
};

// Every planned run's status, in plan order. `slurm`: the states QuerySlurm gave for the
// directory's arrays (empty for a local sweep); `slurm_error`: why it could not answer, if
// so (runs it would have told about are then "unknown", never submittable).
std::vector<RunStatus> SweepRunStatus(const std::string& dir, const SweepPlan& plan,
                                      const std::vector<SlurmArray>& arrays,
                                      const std::map<std::string, SlurmTaskState>& slurm,
                                      const std::string& slurm_error = "");

// Slurm tasks of DIR's arrays still queued or running (0 without arrays); -1 when Slurm
// cannot say. A local sweep refuses a directory with live tasks.
int LiveSlurmTasks(const std::string& dir, std::string* error);

// Prints the counts and one line per run not done; returns 0.
int PrintSweepStatus(const std::string& dir, const SweepPlan& plan, FILE* out = stdout);

// Submits the runs that are submittable, one array per thread count; prints each array's job
// id on stdout. Returns the number of runs submitted. Throws SlurmError.
int SubmitSweep(const std::string& dir, const SweepPlan& plan, const std::string& hrad,
                const SlurmOptions& options, bool retry_failed, bool quiet);

}  // namespace hrad
