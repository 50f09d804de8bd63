// A sweep directory's state with Slurm: see sweep_slurm.h.
#include "bench/sweep_slurm.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "bench/sweep_store.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The last array that held the run, and the run's task index in it; null when none.
const SlurmArray* LastArrayOf(const std::vector<SlurmArray>& arrays, const std::string& id,
                              int* task) {
  for (auto a = arrays.rbegin(); a != arrays.rend(); ++a)
    for (size_t i = 0; i < a->runs.size(); ++i)
      if (a->runs[i] == id) {
        *task = static_cast<int>(i);
        return &*a;
      }
  return nullptr;
}

std::string FirstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

// One past the largest submission number any slurm/submit-<n>.* file uses (readable or not).
int NextSubmission(const std::string& dir) {
  int last = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "slurm", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("submit-", 0) == 0) last = std::max(last, std::atoi(name.c_str() + 7));
  }
  return last + 1;
}

}  // namespace

std::vector<RunStatus> SweepRunStatus(const std::string& dir, const SweepPlan& plan,
                                      const std::vector<SlurmArray>& arrays,
                                      const std::map<std::string, SlurmTaskState>& slurm,
                                      const std::string& slurm_error) {
  const std::map<std::string, json> runs = ReadRuns(dir);
  std::vector<RunStatus> out;
  for (const PlannedRun& p : plan.runs) {
    RunStatus st;
    int task = -1;
    const SlurmArray* a = LastArrayOf(arrays, p.id, &task);
    if (a != nullptr) st.job = a->job_id + "_" + std::to_string(task);
    const auto s = slurm.find(st.job);
    if (s != slurm.end()) st.slurm_state = s->second.state;
    const auto r = runs.find(p.id);
    const bool has_run = r != runs.end();
    if (has_run && StateOfRun(r->second) == RunState::kDone) {
      st.state = "done";
      st.detail = r->second["sweep"].value("host", "");
      out.push_back(st);
      continue;
    }
    // Queued or running again (a failed run re-submitted with --retry-failed) comes before
    // the failure on record: never submitted twice.
    if (s != slurm.end() && s->second.Live()) {
      st.state = s->second.state == "PENDING" ? "pending" : "running";
      st.detail = s->second.node;
      out.push_back(st);
      continue;
    }
    if (a != nullptr && a->job_id.empty() && !has_run) {
      st.state = "unknown";
      st.detail = "slurm/submit-" + std::to_string(a->submission) +
                  ".json has no job id (sbatch interrupted?): look for job name hrad-sweep-" +
                  std::to_string(a->submission) + " in squeue; if it is not there, remove the file";
      out.push_back(st);
      continue;
    }
    if (has_run) {
      st.state = "failed";
      st.detail = FirstLine(r->second["sweep"].value("reason", "?"));
      out.push_back(st);
      continue;
    }
    if (a == nullptr) {
      st.state = "not-submitted";
      out.push_back(st);
      continue;
    }
    if (!slurm_error.empty()) {  // Slurm could not say: maybe still queued or running
      st.state = "unknown";
      st.detail = slurm_error;
      out.push_back(st);
      continue;
    }
    // Ended, or Slurm no longer knows the task, and no run JSON came of it.
    st.state = "failed-in-slurm";
    const std::optional<json> attempt =
        ReadJsonFile((fs::path(dir) / "slurm" / "attempts" / (p.id + ".json")).string());
    const bool started = attempt && attempt->value("job", "") == st.job;
    std::string why =
        st.slurm_state.empty() ? "Slurm no longer knows " + st.job : "Slurm: " + st.slurm_state;
    if (started) {
      const std::string how = attempt->value("state", "");
      why += how == "running"
                 ? "; the task started on " + attempt->value("node", "?") +
                       " and never finished (killed, or its node lost)"
                 : "; the task " + how + " on " + attempt->value("node", "?") +
                       (attempt->contains("reason") ? ": " + attempt->value("reason", "")
                                                    : std::string());
    } else {
      why += "; the task never started";
    }
    st.detail = why;
    st.log_tail = SlurmLogTail(dir, st.job);
    out.push_back(st);
  }
  return out;
}

int PrintSweepStatus(const std::string& dir, const SweepPlan& plan, FILE* out) {
  const std::vector<SlurmArray> arrays = ReadSlurmArrays(dir);
  std::string error;
  const std::map<std::string, SlurmTaskState> slurm =
      arrays.empty() ? std::map<std::string, SlurmTaskState>{} : QuerySlurm(arrays, &error);
  if (!error.empty())
    std::fprintf(out, "warning: %s: states of unfinished runs unknown\n", error.c_str());
  const std::vector<RunStatus> status = SweepRunStatus(dir, plan, arrays, slurm, error);
  std::map<std::string, int> counts;
  for (const RunStatus& s : status) ++counts[s.state];
  std::fprintf(out, "%s: %zu runs:", dir.c_str(), status.size());
  const char* order[] = {"done",    "failed",          "running",
                         "pending", "failed-in-slurm", "not-submitted"};
  for (const char* k : order)
    if (counts[k] > 0) std::fprintf(out, " %d %s", counts[k], k);
  std::fprintf(out, " (%zu Slurm array%s)\n", arrays.size(), arrays.size() == 1 ? "" : "s");
  for (size_t i = 0; i < status.size(); ++i) {
    const RunStatus& s = status[i];
    if (s.state == "done") continue;
    std::fprintf(out, "%-16s %s%s%s%s%s\n", s.state.c_str(), plan.runs[i].id.c_str(),
                 s.job.empty() ? "" : " [", s.job.c_str(), s.job.empty() ? "" : "]",
                 s.detail.empty() ? "" : (": " + s.detail).c_str());
    std::istringstream tail(s.log_tail);  // the task's log, indented
    for (std::string line; std::getline(tail, line);) std::fprintf(out, "    | %s\n", line.c_str());
  }
  return 0;
}

int SubmitSweep(const std::string& dir, const SweepPlan& plan, const std::string& hrad,
                const SlurmOptions& options, bool retry_failed, bool quiet) {
  const std::vector<SlurmArray> arrays = ReadSlurmArrays(dir);
  std::string error;
  const std::map<std::string, SlurmTaskState> slurm = QuerySlurm(arrays, &error);
  if (!error.empty() && !arrays.empty())
    throw SlurmError(error +
                     ": cannot tell which runs are still queued or running, so nothing "
                     "is submitted (a run could go twice)");
  const std::vector<RunStatus> status = SweepRunStatus(dir, plan, arrays, slurm, error);
  std::map<int, std::vector<int>> by_threads;
  int live = 0, kept = 0;
  for (size_t i = 0; i < status.size(); ++i) {
    if (status[i].Submittable(retry_failed))
      by_threads[plan.settings[plan.runs[i].setting].threads].push_back(static_cast<int>(i));
    else if (status[i].state == "running" || status[i].state == "pending" ||
             status[i].state == "unknown")
      ++live;
    else
      ++kept;
  }
  int next = NextSubmission(dir), submitted = 0;
  for (const auto& [threads, all] : by_threads)
    for (size_t from = 0; from < all.size(); from += kMaxArrayTasks) {
      const std::vector<int> runs(all.begin() + from,
                                  all.begin() + std::min(all.size(), from + kMaxArrayTasks));
      const SlurmArray a = SubmitArray(dir, plan, runs, threads, hrad, options, next++);
      submitted += static_cast<int>(runs.size());
      std::printf("%s\n", a.job_id.c_str());
      if (!quiet)
        std::fprintf(stderr, "sweep: submitted job array %s: %zu run%s on %d CPU%s each (%s)\n",
                     a.job_id.c_str(), runs.size(), runs.size() == 1 ? "" : "s", threads,
                     threads == 1 ? "" : "s", a.script.c_str());
    }
  if (!quiet)
    std::fprintf(stderr,
                 "sweep: %d run%s submitted, %d still queued or running, %d kept (done%s); "
                 "`--status` follows them, `--merge` writes summary.json\n",
                 submitted, submitted == 1 ? "" : "s", live, kept,
                 retry_failed ? "" : ", or failed: --retry-failed");
  return submitted;
}

int LiveSlurmTasks(const std::string& dir, std::string* error) {
  const std::vector<SlurmArray> arrays = ReadSlurmArrays(dir);
  if (arrays.empty()) return 0;
  const std::map<std::string, SlurmTaskState> slurm = QuerySlurm(arrays, error);
  if (!error->empty()) return -1;
  int live = 0;
  for (const auto& [task, state] : slurm) live += state.Live();
  return live;
}

}  // namespace hrad
