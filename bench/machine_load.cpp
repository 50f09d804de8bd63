// /proc/stat and /proc/loadavg around a run.
#include "bench/machine_load.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace hrad {

MachineSample SampleMachine() {
  MachineSample s;
  std::ifstream stat("/proc/stat");
  std::string line;
  if (stat && std::getline(stat, line) && line.rfind("cpu ", 0) == 0) {
    std::istringstream in(line.substr(4));
    // user nice system idle iowait irq softirq steal (guest time is inside user)
    long long v[8] = {};
    for (long long& x : v) in >> x;
    const double tick = 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
    s.busy_seconds = (v[0] + v[1] + v[2] + v[5] + v[6] + v[7]) * tick;
    s.steal_seconds = v[7] * tick;
    s.available = true;
  }
  std::ifstream load("/proc/loadavg");
  if (!(load >> s.load_average)) s.available = false;
  rusage self{};
  getrusage(RUSAGE_SELF, &self);
  s.self_cpu_seconds = self.ru_utime.tv_sec + self.ru_utime.tv_usec * 1e-6 + self.ru_stime.tv_sec +
                       self.ru_stime.tv_usec * 1e-6;
  return s;
}

MachineLoad LoadBetween(const MachineSample& before, const MachineSample& after,
                        double child_cpu_seconds, double wall_seconds) {
  MachineLoad l;
  l.available = before.available && after.available;
  if (!l.available) return l;
  l.load_average_before = before.load_average;
  l.load_average_after = after.load_average;
  const double busy = after.busy_seconds - before.busy_seconds;
  const double self = after.self_cpu_seconds - before.self_cpu_seconds;
  l.other_cpu_seconds = std::max(0.0, busy - child_cpu_seconds - self);
  l.steal_seconds = after.steal_seconds - before.steal_seconds;
  l.other_cores = wall_seconds > 0 ? l.other_cpu_seconds / wall_seconds : 0;
  l.under_load = l.other_cores > kUnderLoadCores && l.other_cpu_seconds >= kUnderLoadMinSeconds;
  return l;
}

nlohmann::json MachineLoad::ToJson() const {
  if (!available) return {{"available", false}};
  return {{"available", true},
          {"load_average_before", load_average_before},
          {"load_average_after", load_average_after},
          {"other_cpu_seconds", other_cpu_seconds},
          {"other_cores", other_cores},
          {"steal_seconds", steal_seconds},
          {"under_load", under_load},
          {"rule", "other processes (steal included) above 10 % of one core over the run"}};
}

}  // namespace hrad
