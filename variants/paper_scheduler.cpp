// The paper's scheduler (Algorithm 2, section 4.1), the default: largest unshot power first
// in nearly sequential order, the likely-next-emitter lure heuristic, receivers in patch
// order, and at transfer level the shared task manager (its sorted list naive or optimized,
// --queue).
#include "variants/registry.h"
#include "variants/task_manager.h"

namespace hrad {
namespace {

class PaperScheduler final : public Scheduler {
 public:
  std::string_view Name() const override { return "paper"; }
  // Sequential shooting (Algorithm 1) and element-level parallelism follow the same order.
  bool Schedules(std::string_view variant) const override { return true; }
  int64_t RunTransfers(TransferRun& run) override { return RunTaskManager(run, *this); }
};

HRAD_REGISTER_SCHEDULER(PaperScheduler, "paper");

}  // namespace
}  // namespace hrad
