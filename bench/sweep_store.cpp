// The sweep directory on disk.
#include "bench/sweep_store.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/output_file.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::optional<json> ReadJson(const fs::path& path) { return ReadJsonFile(path.string()); }

void WriteWhole(const fs::path& path, const json& j) {
  WriteFileWhole(path.string(), j.dump(1) + "\n");
}

bool IsRunFile(const fs::path& p) { return p.extension() == ".json"; }

}  // namespace

RunState StateOfRun(const json& run) {
  if (!run.is_object() || !run.contains("sweep")) return RunState::kMissing;
  return run["sweep"].value("status", "") == "ok" ? RunState::kDone : RunState::kFailed;
}

std::optional<json> ReadPlan(const std::string& dir) {
  return ReadJson(fs::path(dir) / "plan.json");
}

std::map<std::string, json> ReadRuns(const std::string& dir) {
  std::map<std::string, json> runs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "runs", ec)) {
    if (!e.is_regular_file() || !IsRunFile(e.path())) continue;
    if (std::optional<json> j = ReadJson(e.path()); j && StateOfRun(*j) != RunState::kMissing)
      runs[e.path().stem().string()] = std::move(*j);
  }
  return runs;
}

SweepStore SweepStore::OpenForTask(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "tmp", ec);
  if (ec) throw SweepStoreError("cannot create '" + dir + "/tmp': " + ec.message());
  SweepStore store(dir, -1);
  return store;
}

SweepStore SweepStore::Open(const std::string& dir, const json& plan, bool force, bool tidy) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "runs", ec);
  if (ec) throw SweepStoreError("cannot create '" + dir + "/runs': " + ec.message());
  const std::string lock_path = (fs::path(dir) / ".lock").string();
  const int fd = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw SweepStoreError("cannot write '" + lock_path + "': " + std::strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    throw SweepStoreError("another sweep is running in '" + dir + "'");
  }
  SweepStore store(dir, fd);
  if (std::optional<json> old = ReadPlan(dir); old && !force) {
    const std::string was = old->value("config_hash", "");
    if (was != plan.value("config_hash", ""))
      throw SweepStoreError("'" + dir + "' holds a sweep of another config (hash " + was +
                            ", now " + plan.value("config_hash", "") +
                            "); use another --out, or --force to keep the runs that still "
                            "match and plan the rest");
  }
  WriteWhole(fs::path(dir) / "plan.json", plan);
  if (tidy) fs::remove_all(fs::path(dir) / "tmp", ec);
  fs::create_directories(fs::path(dir) / "tmp", ec);
  if (ec) throw SweepStoreError("cannot create '" + dir + "/tmp': " + ec.message());
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "runs", ec)) {
    if (!e.is_regular_file()) continue;
    if (!IsRunFile(e.path())) {  // a temp name left by a killed sweep
      if (!tidy) continue;
      store.notes_.push_back("removed half-written " + e.path().string());
      fs::remove(e.path(), ec);
      continue;
    }
    const std::optional<json> j = ReadJson(e.path());
    const RunState state = j ? StateOfRun(*j) : RunState::kMissing;
    if (state == RunState::kMissing) {
      store.notes_.push_back("unreadable " + e.path().string() + ": will run again");
      continue;
    }
    store.states_[e.path().stem().string()] = state;
  }
  return store;
}

SweepStore::SweepStore(SweepStore&& other) noexcept
    : dir_(std::move(other.dir_)),
      lock_fd_(other.lock_fd_),
      states_(std::move(other.states_)),
      notes_(std::move(other.notes_)) {
  other.lock_fd_ = -1;
}

SweepStore::~SweepStore() {
  if (lock_fd_ >= 0) close(lock_fd_);
}

RunState SweepStore::StateOf(const std::string& id) const {
  const auto it = states_.find(id);
  return it == states_.end() ? RunState::kMissing : it->second;
}

void SweepStore::WriteRun(const std::string& id, const json& run) {
  WriteWhole(fs::path(dir_) / "runs" / (id + ".json"), run);
  states_[id] = StateOfRun(run);
}

void SweepStore::WriteSummary(const json& summary) {
  WriteWhole(fs::path(dir_) / "summary.json", summary);
}

std::string SweepStore::ScratchPath(const std::string& id, const std::string& suffix) const {
  return (fs::path(dir_) / "tmp" / (id + "." + suffix)).string();
}

void SweepStore::ClearScratch(const std::string& id) const {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir_) / "tmp", ec))
    if (e.path().filename().string().rfind(id + ".", 0) == 0) fs::remove(e.path(), ec);
}

std::optional<json> ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream s;
  s << in.rdbuf();
  try {
    return json::parse(s.str());
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

}  // namespace hrad
