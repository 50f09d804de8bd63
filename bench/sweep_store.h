// A sweep's directory: plan.json, runs/<id>.json (each written whole: temp name, then
// rename), summary.json, and tmp/ for the children's own output. Resuming keeps finished
// runs, ignores and removes half-written files, and redoes failed runs only when asked.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrad {

// A directory the sweep may not use (changed config without --force, locked, unwritable).
class SweepStoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class RunState { kMissing, kDone, kFailed };

class SweepStore {
 public:
  // Creates DIR if needed and locks it against a second sweep. If DIR/plan.json exists
  // with another config hash, refuses unless `force`. Writes plan.json and, when `tidy`,
  // empties tmp/ and removes half-written run files (not while Slurm tasks may be writing).
  static SweepStore Open(const std::string& dir, const nlohmann::json& plan, bool force,
                         bool tidy = true);
  // For one Slurm array task: no lock (its siblings write beside it), no plan written,
  // nothing removed; WriteRun, ScratchPath and ClearScratch as usual.
  static SweepStore OpenForTask(const std::string& dir);
  SweepStore(SweepStore&& other) noexcept;
  ~SweepStore();

  RunState StateOf(const std::string& id) const;
  void WriteRun(const std::string& id, const nlohmann::json& run);
  void WriteSummary(const nlohmann::json& summary);
  // A path under tmp/ for a child's output ("<id>.<suffix>").
  std::string ScratchPath(const std::string& id, const std::string& suffix) const;
  // Removes tmp/<id>.* (a killed child leaves its own temp files there).
  void ClearScratch(const std::string& id) const;
  const std::string& dir() const { return dir_; }
  // Half-written files removed and unreadable runs found when opening.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  SweepStore(std::string dir, int lock_fd) : dir_(std::move(dir)), lock_fd_(lock_fd) {}
  std::string dir_;
  int lock_fd_ = -1;
  std::map<std::string, RunState> states_;
  std::vector<std::string> notes_;
};

// Read-only views for summaries and dry runs: null when absent or unreadable.
std::optional<nlohmann::json> ReadPlan(const std::string& dir);
// runs/<id>.json that parse; half-written files never count.
std::map<std::string, nlohmann::json> ReadRuns(const std::string& dir);
// The state a run file's contents say.
RunState StateOfRun(const nlohmann::json& run);
// A JSON file's contents; null when absent or unreadable (a half-written file).
std::optional<nlohmann::json> ReadJsonFile(const std::string& path);

}  // namespace hrad
