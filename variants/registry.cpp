// The variant registry and the option names.
#include "variants/registry.h"

#include <algorithm>
#include <map>

namespace hrad {
namespace {

std::map<std::string, VariantRegistry::Factory>& Table() {
  static std::map<std::string, VariantRegistry::Factory> table;
  return table;
}

std::map<std::string, SchedulerRegistry::Factory>& SchedulerTable() {
  static std::map<std::string, SchedulerRegistry::Factory> table;
  return table;
}

}  // namespace

bool SchedulerRegistry::Add(const std::string& name, Factory factory) {
  return SchedulerTable().emplace(name, std::move(factory)).second;
}

std::unique_ptr<Scheduler> SchedulerRegistry::Create(const std::string& name) {
  const auto it = SchedulerTable().find(name);
  return it == SchedulerTable().end() ? nullptr : it->second();
}

std::vector<std::string> SchedulerRegistry::Names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : SchedulerTable()) names.push_back(name);
  return names;
}

std::vector<std::string> SchedulerNames() { return SchedulerRegistry::Names(); }

std::string SchedulerRefuses(const std::string& scheduler, const std::string& variant) {
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  const std::unique_ptr<Scheduler> s = SchedulerRegistry::Create(scheduler);
  if (!s) return "no scheduler '" + scheduler + "' (schedulers: " + join(SchedulerNames()) + ")";
  if (s->Schedules(variant)) return "";
  std::vector<std::string> supported;
  for (const std::string& v : VariantRegistry::Names())
    if (s->Schedules(v)) supported.push_back(v);
  return "scheduler '" + scheduler + "' does not schedule variant '" + variant +
         "' (it schedules: " + join(supported) + ")";
}

bool VariantRegistry::Add(const std::string& name, Factory factory) {
  return Table().emplace(name, std::move(factory)).second;
}

std::unique_ptr<Variant> VariantRegistry::Create(const std::string& name) {
  const auto it = Table().find(name);
  return it == Table().end() ? nullptr : it->second();
}

std::vector<std::string> VariantRegistry::Names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : Table()) names.push_back(name);
  return names;
}

const char* ArenaName(ArenaKind kind) {
  switch (kind) {
    case ArenaKind::kThread: return "thread";
    case ArenaKind::kGlobal: return "global";
    case ArenaKind::kSystem: return "system";
    case ArenaKind::kMimalloc: return "mimalloc";
    case ArenaKind::kJemalloc: return "jemalloc";
  }
  return "?";
}

bool ParseArena(const std::string& name, ArenaKind* kind) {
  for (ArenaKind k : {ArenaKind::kThread, ArenaKind::kGlobal, ArenaKind::kSystem,
                      ArenaKind::kMimalloc, ArenaKind::kJemalloc})
    if (name == ArenaName(k)) return *kind = k, true;
  return false;
}

const char* QueueName(QueueKind kind) { return kind == QueueKind::kNaive ? "naive" : "optimized"; }

bool ParseQueue(const std::string& name, QueueKind* kind) {
  for (QueueKind k : {QueueKind::kNaive, QueueKind::kOptimized})
    if (name == QueueName(k)) return *kind = k, true;
  return false;
}

std::string VariantOptions::Validate() const {
  if (threads < 1 || threads > 1024) return "threads must be in [1, 1024], got " + std::to_string(threads);
  if (!SchedulerRegistry::Create(scheduler)) return SchedulerRefuses(scheduler, "");
  if (!(task_batch_grain >= 1 && task_batch_grain <= 1e6))
    return "--batch-grain must be in [1, 1e6], got " + std::to_string(task_batch_grain);
  return "";
}

}  // namespace hrad
