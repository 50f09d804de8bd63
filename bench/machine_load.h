// How busy the machine was around a run: load average and the CPU time other processes
// took (all CPUs' busy time from /proc/stat, less the run's child and the sweep itself).
#pragma once

#include <nlohmann/json.hpp>

namespace hrad {

struct MachineSample {
  bool available = false;
  double busy_seconds = 0;      // summed over CPUs: user, nice, system, irq, softirq, steal
  double steal_seconds = 0;     // taken by the hypervisor for other guests
  double load_average = 0;      // 1-minute
  double self_cpu_seconds = 0;  // this process's own user + system time
};

MachineSample SampleMachine();

// The rule: a run is under load when other processes (steal included) took more than
// kUnderLoadCores of one core on average over the run's wall time, and at least
// kUnderLoadMinSeconds in all (three clock ticks, so that /proc/stat's rounding alone
// cannot flag a short run).
inline constexpr double kUnderLoadCores = 0.10;
inline constexpr double kUnderLoadMinSeconds = 0.03;

struct MachineLoad {
  bool available = false;
  double load_average_before = 0, load_average_after = 0;
  double other_cpu_seconds = 0;  // what neither the child nor the sweep used
  double other_cores = 0;        // other_cpu_seconds / wall
  double steal_seconds = 0;
  bool under_load = false;

  nlohmann::json ToJson() const;
};

MachineLoad LoadBetween(const MachineSample& before, const MachineSample& after,
                        double child_cpu_seconds, double wall_seconds);

}  // namespace hrad
