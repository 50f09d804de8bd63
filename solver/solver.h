// The sequential core every variant shares: patch hierarchies, the hierarchical transfer of
// unshot radiosity from one emitter to one receiver, push/pull, direct light and results.
// The core decides what is computed; variants decide how transfers are scheduled.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "solver/allocator.h"
#include "solver/effects.h"
#include "solver/element.h"
#include "solver/options.h"
#include "solver/patch_grid.h"
#include "solver/visibility.h"

namespace hrad {

// Work counters of one thread; summed after the timed region.
struct TransferCounters {
  int64_t transfers = 0;      // (emitter, receiver) surface pairs refined
  int64_t element_pairs = 0;  // element pairs examined by the oracle
  int64_t links = 0;          // element pairs accepted (gathered)
  int64_t near_links = 0;     // of those, evaluated with the analytic near-field formula
  int64_t quick_links = 0;    // of those, whole transport below the threshold: no oracle
  int64_t rays = 0;           // visibility rays cast
  int64_t subdivisions = 0;   // mesh elements split (4 children each; receiver side)
  int64_t culled = 0;         // receivers skipped by culling
  int64_t cull_rays = 0;      // rays cast to decide it
  int64_t copied_blocks = 0;  // emitter-copy children copied from the original (lazy copy)
  int64_t pushed_blocks = 0;  // emitter-copy children created by push

  TransferCounters& operator+=(const TransferCounters& o);
};

// What one thread needs to run transfers: where new elements come from, its counters, and
// the power the current transfer delivered to its receiver (for energy accounting).
struct TransferContext {
  ElementAllocator* allocator = nullptr;
  // Set when the emitter hierarchy passed to Transfer is a lazy copy of this one: where the
  // copy is coarser, children are copied from here on demand (or created by push).
  const Element* emitter_source = nullptr;
  // Set when the receiver hierarchy passed to Transfer is a lure of this one (variants): the
  // sibling links' test (SolveOptions::sibling_share) asks whether the receiver element is
  // subdivided here, as a transfer into the receiver itself would (CounterpartSubdivided).
  const Element* receiver_source = nullptr;
  TransferCounters counters;
  Rgb incident{0, 0, 0};  // W arriving at the receiver in the last Transfer()
  // Scratch of ShotReceivers: which patches the current emitter's rays met, and which the
  // neighbourhood query returned.
  std::vector<uint32_t> seen_stamp, near_stamp;
  uint32_t seen_epoch = 0;
  std::vector<int> candidates, met;
  std::vector<float> met_spacing;
  std::vector<Segment> cull_rays;  // reused: 4,096 per shot
  std::vector<int> cull_hits;
  std::vector<float> cull_distance;
};

struct SurfaceResult {
  std::string name;
  double area = 0;
  Rgb radiosity{0, 0, 0};  // area average of B, W/m^2, emission included
  Rgb unshot{0, 0, 0};     // unshot power, W
  int64_t elements = 0;
  int64_t leaves = 0;
};

// Power bookkeeping for closed-scene checks: emitted = absorbed + unshot + escaped.
struct EnergyAccount {
  Rgb emitted{0, 0, 0};   // surface emission + point lights, W
  Rgb absorbed{0, 0, 0};  // by simulated receivers (and direct light), W
  Rgb unshot{0, 0, 0};    // still to be shot, less what is still owed, W
  // What shots delivered beyond what the conservation account allowed (Solver::SettleShot),
  // W; how many shots did; and of it what is still owed (not yet taken from a later shot).
  Rgb overdelivered{0, 0, 0};
  int64_t debts = 0;
  Rgb owed{0, 0, 0};
};

class Solver {
 public:
  // Throws std::invalid_argument for invalid options.
  Solver(Scene scene, const SolveOptions& options);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  const Scene& scene() const { return scene_; }
  const SolveOptions& options() const { return options_; }
  const Effects& effects() const { return effects_; }
  const Visibility& visibility() const { return *visibility_; }
  int patch_count() const { return static_cast<int>(geometry_.size()); }
  const PatchGeometry& geometry(int patch) const { return geometry_[patch]; }
  const ElementLayout& layout(int patch) const { return LayoutOf(geometry_[patch].shape); }
  const Rgb& reflectance(int patch) const { return reflectance_[patch]; }
  Element* root(int patch) const { return roots_[patch]; }
  ElementAllocator& allocator() { return *allocator_; }
  // Keeps an allocator that made elements of these hierarchies alive as long as they are.
  void AdoptAllocator(std::unique_ptr<ElementAllocator> allocator) {
    adopted_allocators_.push_back(std::move(allocator));
  }

  // Absolute oracle threshold (epsilon times the emitted power, W) and minimum element area.
  double threshold() const { return threshold_; }
  double min_element_area() const { return min_area_; }

  // --- Steps of shooting; variants schedule them. ---

  // B = unshot = E + rho * (direct light from point lights); resets the absorbed powers.
  void Initialize(TransferContext& ctx);
  // The receiver can get light from the emitter: distinct, facing each other, receiver not
  // black (all unless effects are forced on).
  bool CanTransfer(int emitter, int receiver) const;
  // The receivers of one shot of `emitter` (whose unshot radiosity is in `emitter_root`), in
  // patch order: every surface CanTransfer admits, less those culled. Culling (on unless
  // options().cull is off) casts rays from the emitter, cosine-distributed from stratified
  // points, to find the surfaces it sees. A surface stays a receiver if a ray met it, if it
  // lies within the rays' spacing of a point they met (and not wholly behind the surface
  // met there), or if it is so close that its unoccluded transport could exceed the
  // oracle's threshold; the transfer then looks at it with its own rays. The rest (behind
  // walls, in other rooms) are skipped. Deterministic for a given `shot`.
  void ShotReceivers(int emitter, const Element* emitter_root, int64_t shot, TransferContext& ctx,
                     std::vector<int>& receivers) const;
  // ShotReceivers in three steps, for variants that trace a shot's rays on several threads:
  // MakeCullingRays builds them in ctx (false when nothing is culled: then every facing
  // surface receives, as ShotReceivers lists them); TraceCullingRays traces rays
  // [begin, end) of ctx's, from any thread (disjoint ranges), counting them in `tracer`;
  // CollectShotReceivers, once all are traced, lists the receivers from ctx's hits.
  bool MakeCullingRays(int emitter, int64_t shot, TransferContext& ctx) const;
  void TraceCullingRays(int emitter, TransferContext& ctx, size_t begin, size_t end,
                        TransferContext& tracer) const;
  void CollectShotReceivers(int emitter, TransferContext& ctx, std::vector<int>& receivers) const;
  // Hierarchical transfer of the emitter hierarchy's unshot radiosity into the receiver's
  // gather accumulators; refines either side with the oracle, creating elements from
  // ctx.allocator. Sets ctx.incident to the power that arrived. Emitter and receiver
  // hierarchies may be copies (variants), as long as they describe those patches.
  void Transfer(int emitter, Element* emitter_root, int receiver, Element* receiver_root,
                TransferContext& ctx) const;
  // Element-level parallelism: refines the top of a transfer on the calling thread, expanding
  // every pair the oracle splits on the receiver side, until at least `min_tasks` pairs are
  // left or none expands. The pairs returned are to be finished by RefinePair, concurrently
  // if wanted: no two share a receiver subtree. Expanded receiver elements are marked
  // touched for PushPull.
  struct ElementPair {
    Element* receiver;
    Element* emitter;
  };
  std::vector<ElementPair> ExpandTransfer(int emitter, Element* emitter_root, int receiver,
                                          Element* receiver_root, TransferContext& ctx,
                                          int min_tasks) const;
  // Finishes one pair of ExpandTransfer (adds to ctx.incident).
  void RefinePair(int emitter, int receiver, const ElementPair& pair, TransferContext& ctx) const;
  // Pushes gathered radiosity to the leaves, adds it to B and unshot, pulls both back up.
  // Radiosity gathered at the root alone updates the root at once and reaches the subtree
  // at the next PushPull or Flush (call it before reading below the root). `root` must be
  // the patch's own root.
  void PushPull(int patch, Element* root) const;
  // Brings the subtree up to date with what PushPull deferred (before the patch shoots, and
  // before results read its leaves).
  void Flush(int patch, Element* root) const;
  void FlushAll() const;
  // Zeroes the unshot radiosity of a whole hierarchy (after the emitter has shot), and with
  // fresh visibility draws counts the shot (shots()).
  void ClearUnshot(int patch, Element* root) const;
  // How many times the patch has shot since Initialize: fresh visibility draws
  // (SolveOptions::fresh_visibility) hash it with the pair.
  // Counted only with fresh draws (0 otherwise).
  uint32_t shots(int patch) const {
    return shots_ ? shots_[patch].load(std::memory_order_relaxed) : 0;
  }
  // Conservation. `shot` is the unshot power an emitter shot (UnshotPowerRgb of its
  // hierarchy when it shot, after RepayDebt) and `delivered` what its transfers brought
  // their receivers (their ctx.incident, summed); call once per shot, from any thread. A
  // shot may deliver more than it shot: each link may misplace up to the oracle's
  // threshold, a weak shot's links are coarse, and in a closed scene the errors of either
  // sign (2.6 % of a shot, standard deviation, in the furnished box at order 1) add up like
  // a random walk, to a gain of 0.1 % after 2,000 shots. The solver keeps the running
  // account of every shot, gain = absorbed + unshot - emitted per channel (unshot net of
  // what is owed); what would take it above 0 is the shot's excess, returned (>= 0 per
  // channel; the account then stands at 0), for the emitter to owe (Owe). So no run
  // creates energy. Taken per shot instead (every shot's excess owed, none of its
  // shortfall kept), the furnished box lost 1.8 % of its energy at order 1.
  Rgb SettleShot(const Rgb& shot, const Rgb& delivered);
  // The emitter owes `excess` (SettleShot's): its next shots send that much less (with the
  // patch's lock held, or single-threaded). Counted in Energy().
  void Owe(int patch, const Rgb& excess);
  // Before the patch shoots (with its lock held): what it owes is taken from its unshot
  // light, each channel scaled down by the same factor everywhere (never below 0, so no
  // shot sends negative light); what its light cannot cover stays owed. Flushes the patch.
  void RepayDebt(int patch, Element* root);
  const Rgb& owed(int patch) const { return owed_[patch]; }
  // Unshot power of a hierarchy, mean over channels (W), from its root (not net of what
  // the patch owes: the sorted list's key).
  double UnshotPower(int patch, const Element* root) const;
  Rgb UnshotPowerRgb(int patch, const Element* root) const;
  // Records what a receiver absorbed from ctx.incident (call with the receiver's lock held).
  void RecordIncident(int receiver, const Rgb& incident);

  // Number of elements created so far (the max_elements guard reads it).
  int64_t element_count() const { return element_count_.load(std::memory_order_relaxed); }
  bool element_budget_reached() const { return element_count() >= options_.max_elements; }

  // --- Results ---
  std::vector<SurfaceResult> SurfaceResults() const;
  EnergyAccount Energy() const;
  HierarchyCounts Counts() const;
  // Radiosity B at patch reference point (s, t), evaluated on the leaf containing it.
  Rgb RadiosityAt(int patch, double s, double t) const;
  // Emitted power (W, mean over channels): what epsilon is relative to.
  double emitted_power() const { return emitted_power_; }

 private:
  friend class TransferKernel;
  const ElementLayout& LayoutOf(Shape s) const {
    return s == Shape::kTriangle ? triangle_layout_ : square_layout_;
  }
  void GatherDirectLight(const PointLight& light, int patch, TransferContext& ctx);
  void GatherAllDirectLight(TransferContext& ctx);
  void NoteSubdivision() const { element_count_.fetch_add(kChildren, std::memory_order_relaxed); }
  // Moves the radiosity PushPull deferred for `patch` (its first `count` coefficients) into
  // `down` and clears it; false if there is none.
  bool TakePending(int patch, int count, double* down) const;

  Scene scene_;
  SolveOptions options_;
  std::vector<PatchGeometry> geometry_;
  std::vector<Rgb> reflectance_;
  std::vector<Rgb> emission_;
  std::vector<Element*> roots_;
  mutable std::vector<float> pending_;  // per patch: radiosity the subtree still lacks
  mutable std::vector<uint8_t> has_pending_;
  std::vector<Rgb> absorbed_;
  std::vector<Rgb> overdelivered_;  // per patch, see Owe
  std::vector<Rgb> owed_;
  std::atomic<double> gain_[kChannels] = {0, 0, 0};  // see SettleShot
  std::vector<int64_t> debts_;
  mutable std::unique_ptr<std::atomic<uint32_t>[]> shots_;  // per patch, see shots()
  std::vector<Vec3> centre_;  // bounding sphere of each patch
  std::vector<double> radius_;
  double max_reflectance_ = 0;
  PatchGrid grid_;
  // Culling's close surfaces, one grid per class of patch area (a factor of 4 apart): a
  // class is searched only as far as its largest patch could take kCloseShare of a shot.
  struct AreaClass {
    double max_area = 0;
    double max_radius = 0;
    PatchGrid grid;
  };
  std::vector<AreaClass> area_classes_;
  ElementLayout square_layout_, triangle_layout_;
  std::unique_ptr<ElementAllocator> allocator_;
  std::vector<std::unique_ptr<ElementAllocator>> adopted_allocators_;
  std::unique_ptr<Visibility> visibility_;
  Effects effects_;
  double plane_tolerance_ = 0;
  double threshold_ = 0;
  double min_area_ = 0;
  double r2_min_ = 0;
  double emitted_power_ = 0;
  Rgb emitted_rgb_{0, 0, 0};
  mutable std::atomic<int64_t> element_count_{0};
};

}  // namespace hrad
