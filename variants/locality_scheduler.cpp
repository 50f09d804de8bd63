// The locality scheduler: the paper's emitter choice and task manager, with each shot's
// receivers sent out nearest first (distance between the patches' centres).
//
// Why a researcher wants it: the nearest receivers get the most light (1/r^2) and are the
// likeliest next emitters, so their unshot power is updated, and the next choice made on
// better keys, before the shot's far, weak transfers are done; the nearest transfers refine
// the most, so they start first and the cheap far ones fill the tail (longest first, less
// idle time at the end of a shot); and transfers that follow each other touch neighbouring
// geometry (Embree's nodes, receiver hierarchies): the paper's locality, as a schedule.
#include <algorithm>

#include "variants/registry.h"
#include "variants/task_manager.h"

namespace hrad {
namespace {

class LocalityScheduler final : public Scheduler {
 public:
  std::string_view Name() const override { return "locality"; }
  bool Schedules(std::string_view variant) const override {
    return variant == "transfer" || variant == "emitter";
  }
  void OrderReceivers(const Solver& core, int emitter, std::vector<int>& receivers) override {
    const Vec3 from = Centre(core.geometry(emitter));
    std::vector<std::pair<double, int>> keyed;  // once per shot: cheap beside its transfers
    keyed.reserve(receivers.size());
    for (int r : receivers) keyed.push_back({LengthSquared(Centre(core.geometry(r)) - from), r});
    std::sort(keyed.begin(), keyed.end());  // ties by patch id: deterministic
    for (size_t i = 0; i < receivers.size(); ++i) receivers[i] = keyed[i].second;
  }
  int64_t RunTransfers(TransferRun& run) override { return RunTaskManager(run, *this); }

 private:
  static Vec3 Centre(const PatchGeometry& g) {
    // A triangle's centroid; a parallelogram's centre.
    return g.shape == Shape::kTriangle ? g.Point(1.0 / 3, 1.0 / 3) : g.Point(0.5, 0.5);
  }
};

HRAD_REGISTER_SCHEDULER(LocalityScheduler, "locality");

}  // namespace
}  // namespace hrad
