// Slurm job arrays for a sweep: see slurm_jobs.h.
#include "bench/slurm_jobs.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/cachegrind.h"
#include "bench/child_process.h"
#include "bench/output_file.h"
#include "bench/sweep_runner.h"
#include "bench/sweep_store.h"
#include "bench/topology.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path SlurmDir(const std::string& dir) { return fs::path(dir) / "slurm"; }

// A command's exit status and what it printed (stdout and stderr together).
struct Captured {
  int status = -1;
  std::string output;
  bool ok() const { return status == 0; }
};

Captured Capture(const std::vector<std::string>& argv) {
  Captured c;
  FILE* pipe = popen((QuotedCommand(argv) + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return c;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) c.output.append(buf, n);
  const int status = pclose(pipe);
  c.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return c;
}

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// Slurm's --time in minutes: the longest run's limit, plus two minutes for the task's own
// start and the write of its result.
std::string DefaultTimeLimit(const SweepPlan& plan, const std::vector<int>& runs) {
  double longest = 0;
  for (int i : runs) {
    const PlannedRun& r = plan.runs[i];
    const SweepSetting& s = plan.settings[r.setting];
    longest =
        std::max(longest, r.cachegrind ? s.cachegrind_time_limit_seconds : s.time_limit_seconds);
  }
  const double minutes = std::min(std::ceil(longest / 60.0) + 2, 365.0 * 24 * 60);
  return std::to_string(static_cast<long>(minutes));
}

std::atomic<bool> g_cancelled{false};
void OnTerm(int) { g_cancelled.store(true); }

}  // namespace

json SlurmArray::ToJson() const {
  return {{"submission", submission},     {"job_id", job_id}, {"threads", threads}, {"runs", runs},
          {"submitted_at", submitted_at}, {"script", script}};
}

SlurmArray SlurmArray::FromJson(const json& j) {
  SlurmArray a;
  a.submission = j.value("submission", 0);
  a.job_id = j.value("job_id", "");
  a.threads = j.value("threads", 1);
  a.runs = j.value("runs", std::vector<std::string>{});
  a.submitted_at = j.value("submitted_at", "");
  a.script = j.value("script", "");
  return a;
}

std::vector<SlurmArray> ReadSlurmArrays(const std::string& dir) {
  std::vector<SlurmArray> arrays;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(SlurmDir(dir), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("submit-", 0) != 0 || e.path().extension() != ".json") continue;
    if (const std::optional<json> j = ReadJsonFile(e.path().string()))
      arrays.push_back(SlurmArray::FromJson(*j));
  }
  std::sort(arrays.begin(), arrays.end(),
            [](const SlurmArray& a, const SlurmArray& b) { return a.submission < b.submission; });
  return arrays;
}

SlurmArray SubmitArray(const std::string& dir, const SweepPlan& plan, const std::vector<int>& runs,
                       int threads, const std::string& hrad, const SlurmOptions& options,
                       int submission) {
  const fs::path slurm = fs::absolute(SlurmDir(dir));
  std::error_code ec;
  fs::create_directories(slurm / "logs", ec);
  fs::create_directories(slurm / "attempts", ec);
  if (ec) throw SlurmError("cannot create '" + slurm.string() + "': " + ec.message());
  const std::string base = "submit-" + std::to_string(submission);
  SlurmArray a;
  a.submission = submission;
  a.threads = threads;
  for (int i : runs) a.runs.push_back(plan.runs[i].id);
  a.script = (slurm / (base + ".sh")).string();

  std::ostringstream sh;
  sh << "#!/bin/bash\n"
     << "# hrad sweep, submission " << submission << ": " << runs.size() << " run"
     << (runs.size() == 1 ? "" : "s") << " on " << threads << " CPU" << (threads == 1 ? "" : "s")
     << " each, one array task per run (written by `hrad sweep --slurm`).\n"
     << "# Task i runs runs[i] of " << base << ".json and writes its run JSON into "
     << fs::absolute(dir).string() << "/runs/.\n"
     << "# Site changes (README \"Clusters\"): --partition, --account, --time and more #SBATCH\n"
     << "# lines come from `hrad sweep --slurm` options; module loads go before the exec.\n"
     << "#SBATCH --job-name=hrad-sweep-" << submission << "\n"
     << "#SBATCH --array=0-" << runs.size() - 1 << "\n"
     << "#SBATCH --ntasks=1\n"
     << "#SBATCH --cpus-per-task=" << threads << "\n"
     << "#SBATCH --output=" << (slurm / "logs" / "%A_%a.log").string() << "\n"
     << "#SBATCH --time=" << (options.time.empty() ? DefaultTimeLimit(plan, runs) : options.time)
     << "\n";
  if (!options.partition.empty()) sh << "#SBATCH --partition=" << options.partition << "\n";
  if (!options.account.empty()) sh << "#SBATCH --account=" << options.account << "\n";
  if (options.exclusive) sh << "#SBATCH --exclusive\n";
  for (const std::string& extra : options.sbatch_args) sh << "#SBATCH " << extra << "\n";
  for (const std::string& line : options.prologue) sh << line << "\n";
  sh << "exec " << QuotedCommand({hrad, "sweep-task", fs::absolute(dir).string()})
     << " --submission " << submission << " --index \"$SLURM_ARRAY_TASK_ID\"\n";
  WriteFileWhole(a.script, sh.str());
  fs::permissions(a.script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add,
                  ec);
  WriteFileWhole((slurm / (base + ".json")).string(), a.ToJson().dump(1) + "\n");

  const Captured c = Capture({"sbatch", "--parsable", a.script});
  if (!c.ok()) {
    fs::remove(slurm / (base + ".json"), ec);
    throw SlurmError("sbatch " + a.script + " failed (exit status " + std::to_string(c.status) +
                     "): " + Trimmed(c.output));
  }
  // --parsable prints "jobid" or "jobid;cluster" (after any warnings, on the last line).
  std::string last = Trimmed(c.output);
  if (const size_t nl = last.find_last_of('\n'); nl != std::string::npos)
    last = last.substr(nl + 1);
  a.job_id = last.substr(0, last.find(';'));
  if (a.job_id.empty() || a.job_id.find_first_not_of("0123456789") != std::string::npos)
    throw SlurmError("sbatch printed no job id: '" + Trimmed(c.output) + "'");
  a.submitted_at = UtcTimestamp();
  WriteFileWhole((slurm / (base + ".json")).string(), a.ToJson().dump(1) + "\n");
  return a;
}

std::string SlurmInputProblem(const std::string& dir, const SlurmOptions& options) {
  const std::string abs = fs::absolute(dir).string();
  for (char c : abs)
    if (std::isspace(static_cast<unsigned char>(c)) ||
        std::iscntrl(static_cast<unsigned char>(c)) || c == '%')
      return "the sweep directory '" + abs +
             "' has a blank, a control character or a '%': #SBATCH --output cannot name a "
             "log under it (use another --out)";
  auto one_line = [](const std::string& what, const std::string& v) -> std::string {
    for (char c : v)
      if (c == '\n' || c == '\r' || c == '\0') return what + " holds a line break";
    return "";
  };
  for (const auto& [what, v] :
       {std::pair<std::string, std::string>{"--partition", options.partition},
        {"--account", options.account},
        {"--time", options.time}}) {
    if (std::string p = one_line(what, v); !p.empty()) return p;
    if (v.find_first_of(" \t") != std::string::npos) return what + " '" + v + "' holds a blank";
  }
  for (const std::string& a : options.sbatch_args)
    if (std::string p = one_line("--sbatch-arg", a); !p.empty()) return p;
  for (const std::string& a : options.prologue)
    if (std::string p = one_line("--task-prologue", a); !p.empty()) return p;
  return "";
}

bool SlurmTaskState::Live() const {
  static const char* kLive[] = {"PENDING",   "RUNNING",      "CONFIGURING", "COMPLETING",
                                "REQUEUED",  "RESIZING",     "SUSPENDED",   "STAGE_OUT",
                                "SIGNALING", "REQUEUE_HOLD", "REQUEUE_FED", "RESV_DEL_HOLD"};
  for (const char* s : kLive)
    if (state == s) return true;
  return false;
}

std::map<std::string, SlurmTaskState> QuerySlurm(const std::vector<SlurmArray>& arrays,
                                                 std::string* error) {
  std::map<std::string, SlurmTaskState> states;
  error->clear();
  for (const SlurmArray& a : arrays) {
    if (a.job_id.empty()) continue;
    // squeue knows live tasks, and finished ones until MinJobAge; sacct (when the cluster
    // keeps accounting) knows the rest; a pending array shows as one line "JOB_[0-3]".
    auto parse = [&](const Captured& c, const char* source) {
      std::istringstream lines(c.output);
      std::string line;
      int found = 0;
      while (std::getline(lines, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string w; std::getline(ss, w, '|');) f.push_back(w);
        if (f.size() < 2 || f[0].rfind(a.job_id + "_", 0) != 0) continue;
        f.resize(3);  // a pending task has no node: "1_0|PENDING|"
        std::string state = f[1].substr(0, f[1].find(' '));  // "CANCELLED by 0"
        const std::string tasks = f[0].substr(a.job_id.size() + 1);
        std::vector<int> ids;
        if (!tasks.empty() && tasks.front() == '[') {  // "[0-3]", "[1,4-5%2]"
          std::stringstream ranges(tasks.substr(1, tasks.find_first_of("]%") - 1));
          for (std::string r; std::getline(ranges, r, ',');) {
            const size_t dash = r.find('-');
            const int lo = std::atoi(r.c_str());
            const int hi = dash == std::string::npos ? lo : std::atoi(r.c_str() + dash + 1);
            for (int i = lo; i <= hi && i - lo < 100000; ++i) ids.push_back(i);
          }
        } else {
          ids.push_back(std::atoi(tasks.c_str()));
        }
        for (int i : ids) {
          const std::string key = a.job_id + "_" + std::to_string(i);
          if (states.count(key) && std::string(source) != "squeue") continue;
          states[key] = {state, f[2], source};
          ++found;
        }
      }
      return found;
    };
    const Captured q =
        Capture({"squeue", "-h", "-r", "--states=all", "-j", a.job_id, "-o", "%i|%T|%N"});
    if (q.ok())
      parse(q, "squeue");
    else if (q.output.find("Invalid job id") == std::string::npos && error->empty())
      *error = "squeue failed (exit status " + std::to_string(q.status) + "): " + Trimmed(q.output);
    const Captured s =
        Capture({"sacct", "-n", "-P", "-X", "-j", a.job_id, "-o", "JobID,State,NodeList"});
    if (s.ok()) parse(s, "sacct");
  }
  return states;
}

std::string SlurmLogTail(const std::string& dir, const std::string& job_task, int lines) {
  std::ifstream in(SlurmDir(dir) / "logs" / (job_task + ".log"));
  if (!in) return "";
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(line);
    if (static_cast<int>(tail.size()) > lines) tail.pop_front();
  }
  std::string out;
  for (const std::string& l : tail) out += l + "\n";
  return out;
}

int RunSlurmTask(const std::string& dir, int submission, int index) {
  if (index < 0) {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    index = id ? std::atoi(id) : -1;
  }
  const std::optional<json> record =
      ReadJsonFile((SlurmDir(dir) / ("submit-" + std::to_string(submission) + ".json")).string());
  const std::optional<json> plan_json = ReadJsonFile((fs::path(dir) / "plan.json").string());
  if (!record || !plan_json) {
    std::fprintf(stderr, "hrad: error: %s: no readable plan.json or slurm/submit-%d.json\n",
                 dir.c_str(), submission);
    return 2;
  }
  const SlurmArray a = SlurmArray::FromJson(*record);
  if (index < 0 || index >= static_cast<int>(a.runs.size())) {
    std::fprintf(stderr, "hrad: error: task index %d outside submission %d's %zu runs\n", index,
                 submission, a.runs.size());
    return 2;
  }
  const std::string id = a.runs[index];
  const SweepPlan plan = PlanFromJson(*plan_json);
  int planned = -1;
  for (size_t i = 0; i < plan.runs.size(); ++i)
    if (plan.runs[i].id == id) planned = static_cast<int>(i);
  if (planned < 0) {
    std::fprintf(stderr, "hrad: error: run %s is not in %s/plan.json (the sweep was re-planned)\n",
                 id.c_str(), dir.c_str());
    return 2;
  }

  auto env = [](const char* name) {
    const char* v = std::getenv(name);
    return std::string(v ? v : "");
  };
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::string job = env("SLURM_ARRAY_JOB_ID").empty() ? a.job_id : env("SLURM_ARRAY_JOB_ID");
  const std::string job_task = job + "_" + std::to_string(index);
  const int cpus = std::atoi(env("SLURM_CPUS_PER_TASK").c_str());
  json attempt = {{"run", id},
                  {"job", job_task},
                  {"job_id", env("SLURM_JOB_ID")},
                  {"submission", submission},
                  {"node", env("SLURMD_NODENAME").empty() ? host : env("SLURMD_NODENAME")},
                  {"host", host},
                  {"partition", env("SLURM_JOB_PARTITION")},
                  {"cpus_per_task", cpus},
                  {"started_at", UtcTimestamp()},
                  {"state", "running"}};
  const fs::path attempt_path = SlurmDir(dir) / "attempts" / (id + ".json");
  std::error_code ec;
  fs::create_directories(attempt_path.parent_path(), ec);
  auto record_attempt = [&](const std::string& state, const std::string& reason) {
    attempt["state"] = state;
    if (state != "running") attempt["ended_at"] = UtcTimestamp();
    if (!reason.empty()) attempt["reason"] = reason;
    WriteFileWhole(attempt_path.string(), attempt.dump(1) + "\n");
  };
  struct sigaction sa {};
  sa.sa_handler = OnTerm;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  record_attempt("running", "");
  std::fprintf(stderr, "sweep-task: %s on %s (%s, %d CPU%s)\n", id.c_str(), host, job_task.c_str(),
               cpus, cpus == 1 ? "" : "s");

  const SweepSetting& s = plan.settings[plan.runs[planned].setting];
  SweepStore store = SweepStore::OpenForTask(dir);
  const json slurm = {{"job", job_task},
                      {"node", attempt["node"]},
                      {"partition", attempt["partition"]},
                      {"cpus_per_task", cpus}};
  // What the node cannot run is a failed run, recorded (as a local sweep records a failure):
  // a re-submission then runs it again only with --retry-failed, not forever.
  auto refuse = [&](const std::string& why) {
    store.WriteRun(id, {{"sweep",
                         {{"id", id},
                          {"setting", s.id},
                          {"repetition", plan.runs[planned].repetition},
                          {"cachegrind", plan.runs[planned].cachegrind},
                          {"status", "failed"},
                          {"reason", why},
                          {"started_at", attempt["started_at"]},
                          {"host", host},
                          {"machine", MachineClass(TopologyJson())},
                          {"slurm", slurm}}}});
    record_attempt("failed", why);
    std::fprintf(stderr, "sweep-task: %s: %s\n", id.c_str(), why.c_str());
    return 0;
  };
  if (cpus > 0 && cpus < s.threads)
    return refuse("the allocation has " + std::to_string(cpus) + " CPUs, the run wants " +
                  std::to_string(s.threads) + " threads");
  std::optional<CachegrindSetup> cachegrind;
  if (plan.runs[planned].cachegrind) {
    cachegrind = FindCachegrind();
    if (!cachegrind->available) return refuse("a cachegrind run, but " + cachegrind->why);
  }
  const PlannedRunOutcome r =
      RunPlannedRun(plan, planned, store, SelfExecutable(), cachegrind ? &*cachegrind : nullptr,
                    &g_cancelled, {}, {{"slurm", slurm}});
  if (r.interrupted) {
    record_attempt("cancelled", "SIGTERM (scancel, the time limit or preemption): not recorded");
    std::fprintf(stderr, "sweep-task: %s cancelled after %.1f s: not recorded\n", id.c_str(),
                 r.wall_seconds);
    return 143;
  }
  record_attempt(r.ok ? "ok" : "failed", r.reason);
  std::fprintf(stderr, "sweep-task: %s %s in %.1f s\n", id.c_str(), r.what.c_str(), r.wall_seconds);
  return 0;
}

}  // namespace hrad
