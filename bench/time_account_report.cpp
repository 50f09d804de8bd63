// The time account, as JSON and as a table.
#include "bench/time_account_report.h"

#include <string>

namespace hrad {

nlohmann::json TimeAccountJson(const TimeAccount& a) {
  const double hz = a.cycles_per_second > 0 ? a.cycles_per_second : 1.0;
  const auto s = [hz](uint64_t cycles) { return static_cast<double>(cycles) / hz; };
  nlohmann::json phases = nlohmann::json::object(), locks = nlohmann::json::object();
  for (int k = 0; k < kPhases; ++k) phases[PhaseName(static_cast<Phase>(k))] = s(a.phases[k]);
  for (int k = 0; k < kLockClasses; ++k)
    locks[LockClassName(static_cast<LockClass>(k))] = s(a.lock_wait[k]);
  return {{"threads", a.threads},
          {"threads_x_wall_seconds", a.threads * a.wall_seconds},
          {"setup_seconds", s(a.setup)},
          {"startup_seconds", s(a.startup)},
          {"phase_seconds", phases},
          {"lock_wait_seconds", locks},
          {"idle_task_seconds", s(a.idle_task)},
          {"final_barrier_seconds", s(a.final_barrier)},
          {"wrap_up_seconds", s(a.wrap_up)},
          {"accounted_seconds", s(a.Accounted())},
          {"unaccounted_share", a.UnaccountedShare()}};
}

void PrintTimeAccount(std::FILE* out, const TimeAccount& a) {
  const double hz = a.cycles_per_second > 0 ? a.cycles_per_second : 1.0;
  const double total = a.threads * a.wall_seconds;
  std::fprintf(out, "hrad: where the time went: %d thread%s x %.3f s = %.3f s\n", a.threads,
               a.threads == 1 ? "" : "s", a.wall_seconds, total);
  const auto line = [&](const std::string& name, uint64_t cycles) {
    if (cycles == 0) return;
    const double sec = static_cast<double>(cycles) / hz;
    std::fprintf(out, "hrad:   %-26s %10.3f s %6.1f %%\n", name.c_str(), sec,
                 total > 0 ? 100 * sec / total : 0.0);
  };
  line("serial set-up", a.setup);
  line("start-up", a.startup);
  for (int k = 0; k < kPhases; ++k) line(PhaseName(static_cast<Phase>(k)), a.phases[k]);
  for (int k = 0; k < kLockClasses; ++k)
    line(std::string("lock wait: ") + LockClassName(static_cast<LockClass>(k)), a.lock_wait[k]);
  line("idle for tasks", a.idle_task);
  line("final barrier", a.final_barrier);
  line("serial wrap-up", a.wrap_up);
  std::fprintf(out, "hrad:   %-26s %10.3f s %6.2f %%\n", "unaccounted",
               a.UnaccountedShare() * total, 100 * a.UnaccountedShare());
}

}  // namespace hrad
