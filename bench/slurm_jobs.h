// A sweep's runs as Slurm job arrays: the batch scripts `hrad sweep --slurm` writes and
// submits, the records it keeps of them, what Slurm says of their tasks, and the array task
// itself (`hrad sweep-task`). Slurm distributes; each task runs one planned run exactly as
// the local sweep does (sweep_runner.h) and writes its run JSON whole into DIR/runs/.
//
// DIR/slurm/submit-<n>.json   one array: its runs (task i runs runs[i]), threads, job id
// DIR/slurm/submit-<n>.sh     its batch script (what a site edits: partition, account, modules)
// DIR/slurm/logs/<job>_<i>.log  each task's stdout and stderr
// DIR/slurm/attempts/<run>.json the last task that ran a run: job, node, start, how it ended
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/sweep_plan.h"

namespace hrad {

// sbatch refused, Slurm's commands missing or failing, a record unreadable.
class SlurmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SlurmOptions {
  std::string partition;                 // --partition ("" : the cluster's default)
  std::string time;                      // --time ("" : from the runs' time limits)
  std::string account;                   // --account
  bool exclusive = false;                // --exclusive: a whole node per task
  std::vector<std::string> sbatch_args;  // more #SBATCH lines, as given
  std::vector<std::string> prologue;     // shell lines before the task (module loads)
  bool Given() const {
    return !partition.empty() || !time.empty() || !account.empty() || exclusive ||
           !sbatch_args.empty() || !prologue.empty();
  }
};

// What a batch script cannot hold (a line break in an option, a blank or a `%` in the sweep
// directory's path, which #SBATCH --output would split or expand): the reason, or "".
std::string SlurmInputProblem(const std::string& dir, const SlurmOptions& options);

// Arrays are split to stay within Slurm's default MaxArraySize (1001: indices 0..1000).
inline constexpr int kMaxArrayTasks = 1000;

// One submitted array.
struct SlurmArray {
  int submission = 0;
  std::string job_id;  // the array's job id, as sbatch --parsable printed it
  int threads = 1;     // every run in it; each task asks for this many CPUs
  std::vector<std::string> runs;
  std::string submitted_at, script;
  nlohmann::json ToJson() const;
  static SlurmArray FromJson(const nlohmann::json& j);
};

// The arrays submitted into DIR, by submission number.
std::vector<SlurmArray> ReadSlurmArrays(const std::string& dir);

// Writes DIR/slurm/submit-<n>.{sh,json} for `runs` (plan.runs indices, all with `threads`
// threads), submits the script with sbatch and returns the record (also written).
SlurmArray SubmitArray(const std::string& dir, const SweepPlan& plan, const std::vector<int>& runs,
                       int threads, const std::string& hrad, const SlurmOptions& options,
                       int submission);

// What Slurm says of one array task.
struct SlurmTaskState {
  std::string state;  // PENDING, RUNNING, COMPLETED, CANCELLED, FAILED, TIMEOUT, …
  std::string node;
  std::string source;  // "squeue", "sacct" or "scontrol"
  bool Live() const;   // pending, running, or still being set up or torn down
};
// "<job>_<task>" -> its state, for every task Slurm still knows of in these arrays. When
// squeue cannot answer (no controller, not installed), `error` says why: what the map lacks
// is then unknown, not ended.
std::map<std::string, SlurmTaskState> QuerySlurm(const std::vector<SlurmArray>& arrays,
                                                 std::string* error);

// The last lines (at most `lines`) of a task's log, "" when it has none.
std::string SlurmLogTail(const std::string& dir, const std::string& job_task, int lines = 8);

// The array task: runs task `index` of submission `submission` in DIR (SLURM_ARRAY_TASK_ID
// when index < 0). Writes the attempt record before and after; SIGTERM (scancel, the time
// limit, preemption) kills the run and records it as cancelled, no run JSON, so that a
// re-submission runs it again. Returns the exit status: 0 when the run ran (ok or failed,
// recorded), 143 when cancelled, 2 on a bad directory or index.
int RunSlurmTask(const std::string& dir, int submission, int index);

}  // namespace hrad
