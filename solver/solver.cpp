// Solver state, initialisation, push/pull and results.
#include "solver/solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solver/check.h"
#include "solver/sync.h"

namespace hrad {

TransferCounters& TransferCounters::operator+=(const TransferCounters& o) {
  transfers += o.transfers;
  element_pairs += o.element_pairs;
  links += o.links;
  near_links += o.near_links;
  quick_links += o.quick_links;
  rays += o.rays;
  subdivisions += o.subdivisions;
  culled += o.culled;
  cull_rays += o.cull_rays;
  copied_blocks += o.copied_blocks;
  pushed_blocks += o.pushed_blocks;
  return *this;
}

Solver::Solver(Scene scene, const SolveOptions& options)
    : scene_(std::move(scene)), options_(options) {
  if (const std::string why = options_.Validate(); !why.empty()) throw std::invalid_argument(why);
  if (scene_.patches.empty()) throw std::invalid_argument("the scene has no surfaces");
  square_layout_ = ElementLayout(Shape::kParallelogram, options_.order);
  triangle_layout_ = ElementLayout(Shape::kTriangle, options_.order);
  allocator_ = std::make_unique<ArenaAllocator>();

  const int n = static_cast<int>(scene_.patches.size());
  geometry_.reserve(n);
  for (const Patch& p : scene_.patches) {
    geometry_.emplace_back(p);
    const Material& m = scene_.MaterialOf(p);
    reflectance_.push_back(m.reflectance);
    emission_.push_back(m.emission);
  }
  const double diagonal = scene_.Bounds().Diagonal();
  plane_tolerance_ = kPlaneTolerance * diagonal;
  r2_min_ = (1e-7 * diagonal) * (1e-7 * diagonal);
  min_area_ = options_.min_area * scene_.TotalArea();
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < kChannels; ++c) emitted_rgb_[c] += emission_[i][c] * geometry_[i].area;
  for (const PointLight& l : scene_.point_lights)
    for (int c = 0; c < kChannels; ++c) emitted_rgb_[c] += l.power[c];
  emitted_power_ = Mean(emitted_rgb_);
  threshold_ = options_.epsilon * emitted_power_;

  visibility_ = std::make_unique<Visibility>(scene_);
  effects_ = AnalyzeEffects(scene_, geometry_, options_.force_all_effects);

  std::vector<Bounds3> boxes;
  for (const Patch& p : scene_.patches) {
    Bounds3 b;
    const auto corners = p.Corners();
    for (int k = 0; k < p.CornerCount(); ++k) b.Add(corners[k]);
    centre_.push_back(b.Center());
    radius_.push_back(0.5 * b.Diagonal());
    boxes.push_back(b);
  }
  grid_ = PatchGrid(boxes);
  double max_patch_area = 0;
  for (int i = 0; i < n; ++i) {
    max_patch_area = std::max(max_patch_area, geometry_[i].area);
    max_reflectance_ = std::max(max_reflectance_, MaxComponent(reflectance_[i]));
  }
  constexpr int kAreaClasses = 16;  // the last holds everything below 4^-15 of the largest
  std::vector<std::vector<int>> members(kAreaClasses);
  area_classes_.assign(kAreaClasses, AreaClass{});
  for (int i = 0; i < n; ++i) {
    const double a = geometry_[i].area;
    const int k = a > 0 ? std::clamp(static_cast<int>(std::floor(0.5 * std::log2(max_patch_area / a))), 0,
                                     kAreaClasses - 1)
                        : kAreaClasses - 1;
    members[k].push_back(i);
    area_classes_[k].max_area = std::max(area_classes_[k].max_area, a);
    area_classes_[k].max_radius = std::max(area_classes_[k].max_radius, radius_[i]);
  }
  for (int k = 0; k < kAreaClasses; ++k) area_classes_[k].grid = PatchGrid(boxes, members[k]);
  std::erase_if(area_classes_, [](const AreaClass& c) { return c.grid.empty(); });
  roots_.resize(n, nullptr);
  pending_.assign(static_cast<size_t>(n) * kChannels * kMaxBasis, 0.0f);
  has_pending_.assign(n, 0);
  absorbed_.assign(n, Rgb{0, 0, 0});
  overdelivered_.assign(n, Rgb{0, 0, 0});
  owed_.assign(n, Rgb{0, 0, 0});
  debts_.assign(n, 0);
  // Only fresh draws read the shot counts: frozen runs allocate and count nothing more (an
  // extra array moved the heap's layout, and cachegrind's simulated D1 misses with it, by
  // 13.5 % on one regression case).
  if (options_.fresh_visibility) shots_ = std::make_unique<std::atomic<uint32_t>[]>(n);
  for (int i = 0; i < n; ++i) roots_[i] = NewRoot(layout(i), *allocator_);
  element_count_ = n;
}

Solver::~Solver() {
  for (int i = 0; i < patch_count(); ++i) FreeHierarchy(roots_[i], layout(i));
}

void Solver::Initialize(TransferContext& ctx) {
  std::fill(pending_.begin(), pending_.end(), 0.0f);
  std::fill(has_pending_.begin(), has_pending_.end(), 0);
  for (int i = 0; i < patch_count(); ++i) {
    const ElementLayout& l = layout(i);
    ClearUnshot(i, roots_[i]);
    // Reset B to the emission everywhere: b_0 = E sqrt(A) on each element, others 0.
    std::vector<Element*> stack = {roots_[i]};
    while (!stack.empty()) {
      Element* e = stack.back();
      stack.pop_back();
      const double sqrt_a = std::sqrt(ElementFrame(geometry_[i], *e).area);
      float* b = l.B(e);
      float* u = l.Unshot(e);
      float* g = l.Gather(e);
      for (int k = 0; k < kChannels * l.count(); ++k) b[k] = u[k] = g[k] = 0;
      for (int c = 0; c < kChannels; ++c)
        b[c * l.count()] = u[c * l.count()] = static_cast<float>(emission_[i][c] * sqrt_a);
      // Uniform emission: the subtree's leaves hold exactly what this element holds.
      e->unshot_energy = static_cast<float>(SquaredNorm(u, kChannels * l.count()));
      e->touched = 0;
      if (!e->IsLeaf())
        for (int c = 0; c < kChildren; ++c) stack.push_back(l.Child(e, c));
    }
    absorbed_[i] = {0, 0, 0};
    overdelivered_[i] = {0, 0, 0};
    owed_[i] = {0, 0, 0};
    debts_[i] = 0;
    if (shots_) shots_[i].store(0, std::memory_order_relaxed);  // ClearUnshot counted one
  }
  if (effects_.direct_light) GatherAllDirectLight(ctx);
  // The conservation account (SettleShot) starts from what direct light left: the
  // point lights' power that reached no surface is lost, and only that.
  const EnergyAccount start = Energy();
  for (int c = 0; c < kChannels; ++c)
    gain_[c].store(start.absorbed[c] + start.unshot[c] - start.emitted[c], std::memory_order_relaxed);
}

void Solver::GatherAllDirectLight(TransferContext& ctx) {
  for (const PointLight& light : scene_.point_lights) {
    for (int i = 0; i < patch_count(); ++i) {
      const bool black = MaxComponent(reflectance_[i]) <= 0;
      if (black && !options_.force_all_effects) continue;
      if (!options_.force_all_effects) {
        // Facing: some corner of the patch has the light in front of it.
        const double d = Dot(geometry_[i].normal, light.position - geometry_[i].origin);
        if (d <= plane_tolerance_) continue;
      }
      GatherDirectLight(light, i, ctx);
      for (int c = 0; c < kChannels; ++c)
        absorbed_[i][c] += (1 - reflectance_[i][c]) * ctx.incident[c];
      PushPull(i, roots_[i]);
    }
  }
}

bool Solver::CanTransfer(int emitter, int receiver) const {
  if (emitter == receiver) return false;
  if (options_.force_all_effects) return true;
  if (MaxComponent(reflectance_[receiver]) <= 0) return false;
  // Bounding spheres settle most pairs: a sphere wholly behind a plane has no corner in
  // front of it; one wholly in front has all of them.
  const PatchGeometry& r = geometry_[receiver];
  const PatchGeometry& e = geometry_[emitter];
  const double re = Dot(r.normal, centre_[emitter] - r.origin);
  const double er = Dot(e.normal, centre_[receiver] - e.origin);
  if (re < -radius_[emitter] - plane_tolerance_ || er < -radius_[receiver] - plane_tolerance_)
    return false;
  if (re > radius_[emitter] + plane_tolerance_ && er > radius_[receiver] + plane_tolerance_)
    return true;
  return FacesEachOther(r, e, plane_tolerance_);
}

namespace {

void PushPullRec(Element* e, const double* down, const ElementLayout& l) {
  const int n = l.count();
  const int m = kChannels * n;
  double acc[kChannels * kMaxBasis];
  float* g = l.Gather(e);
  bool nonzero = false;
  for (int i = 0; i < m; ++i) {
    acc[i] = g[i] + (down ? down[i] : 0.0);
    g[i] = 0;
    nonzero |= acc[i] != 0;
  }
  e->touched = 0;
  float* b = l.B(e);
  float* u = l.Unshot(e);
  if (e->IsLeaf()) {
    if (nonzero) {
      for (int i = 0; i < m; ++i) {
        b[i] = static_cast<float>(b[i] + acc[i]);
        u[i] = static_cast<float>(u[i] + acc[i]);
      }
      e->unshot_energy = static_cast<float>(SquaredNorm(u, m));
    }
    return;
  }
  const Basis& basis = l.basis();
  bool changed = false;
  for (int c = 0; c < kChildren; ++c) {
    Element* child = l.Child(e, c);
    if (!nonzero && !child->touched) continue;
    changed = true;
    if (!nonzero) {
      PushPullRec(child, nullptr, l);
      continue;
    }
    double cd[kChannels * kMaxBasis];
    const auto& push = basis.Push(c);
    for (int ch = 0; ch < kChannels; ++ch)
      for (int i = 0; i < n; ++i) {
        double v = 0;
        for (int j = 0; j < n; ++j) v += push[i][j] * acc[ch * n + j];
        cd[ch * n + i] = v;
      }
    PushPullRec(child, cd, l);
  }
  if (!changed) return;
  // Pull: the parent's coefficients are the L2 projection of its children's.
  double pb[kChannels * kMaxBasis] = {}, pu[kChannels * kMaxBasis] = {};
  for (int c = 0; c < kChildren; ++c) {
    const Element* child = l.Child(e, c);
    const float* cb = l.B(child);
    const float* cu = l.Unshot(child);
    const auto& push = basis.Push(c);
    for (int ch = 0; ch < kChannels; ++ch)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          pb[ch * n + j] += push[i][j] * cb[ch * n + i];
          pu[ch * n + j] += push[i][j] * cu[ch * n + i];
        }
  }
  for (int i = 0; i < m; ++i) {
    b[i] = static_cast<float>(pb[i]);
    u[i] = static_cast<float>(pu[i]);
  }
  double energy = 0;
  for (int c = 0; c < kChildren; ++c) energy += l.Child(e, c)->unshot_energy;
  e->unshot_energy = static_cast<float>(energy);
}

}  // namespace

void Solver::PushPull(int patch, Element* root) const {
  if (!root->touched) return;
  const PhaseScope phase(Phase::kPushPull);
  const ElementLayout& l = layout(patch);
  const int m = kChannels * l.count();
  float* pending = &pending_[static_cast<size_t>(patch) * kChannels * kMaxBasis];
  bool below = false;  // anything gathered under the root?
  if (!root->IsLeaf())
    for (int c = 0; c < kChildren && !below; ++c) below = l.Child(root, c)->touched;
  if (!root->IsLeaf() && !below) {
    // Only the root received: its own coefficients take it now (the root is what the
    // sorted list and the results read); the push to its subtree waits in `pending` until
    // something reads below the root (Flush). A shot into a refined receiver then costs
    // O(1), not O(its elements).
    float* g = l.Gather(root);
    float* b = l.B(root);
    float* u = l.Unshot(root);
    double dot = 0, gg = 0;  // Parseval: the subtree's unshot energy grows by 2<u,g> + |g|^2
    for (int i = 0; i < m; ++i) {
      dot += static_cast<double>(u[i]) * g[i];
      gg += static_cast<double>(g[i]) * g[i];
      b[i] += g[i];
      u[i] += g[i];
      pending[i] += g[i];
      g[i] = 0;
    }
    root->unshot_energy = static_cast<float>(std::max(0.0, root->unshot_energy + 2 * dot + gg));
    root->touched = 0;
    has_pending_[patch] = 1;
    return;
  }
  double down[kChannels * kMaxBasis];
  PushPullRec(root, TakePending(patch, m, down) ? down : nullptr, l);
}

bool Solver::TakePending(int patch, int count, double* down) const {
  if (!has_pending_[patch]) return false;
  float* pending = &pending_[static_cast<size_t>(patch) * kChannels * kMaxBasis];
  for (int i = 0; i < count; ++i) down[i] = pending[i], pending[i] = 0;
  has_pending_[patch] = 0;
  return true;
}

void Solver::Flush(int patch, Element* root) const {
  // The root already holds the pending radiosity; pushing it down and pulling back leaves
  // the root as it is and brings its subtree up to date.
  if (!has_pending_[patch]) return;
  const PhaseScope phase(Phase::kPushPull);
  const ElementLayout& l = layout(patch);
  double down[kChannels * kMaxBasis];
  if (TakePending(patch, kChannels * l.count(), down)) PushPullRec(root, down, l);
}

void Solver::FlushAll() const {
  for (int i = 0; i < patch_count(); ++i) Flush(i, roots_[i]);
}

void Solver::ClearUnshot(int patch, Element* root) const {
  if (shots_) shots_[patch].fetch_add(1, std::memory_order_relaxed);
  const ElementLayout& l = layout(patch);
  std::vector<Element*> stack = {root};
  while (!stack.empty()) {
    Element* e = stack.back();
    stack.pop_back();
    float* u = l.Unshot(e);
    for (int k = 0; k < kChannels * l.count(); ++k) u[k] = 0;
    e->unshot_energy = 0;
    if (!e->IsLeaf())
      for (int c = 0; c < kChildren; ++c) stack.push_back(l.Child(e, c));
  }
}

Rgb Solver::UnshotPowerRgb(int patch, const Element* root) const {
  const ElementLayout& l = layout(patch);
  const double sqrt_a = std::sqrt(geometry_[patch].area);
  const float* u = l.Unshot(root);
  return {u[0] * sqrt_a, u[l.count()] * sqrt_a, u[2 * l.count()] * sqrt_a};
}

double Solver::UnshotPower(int patch, const Element* root) const {
  return Mean(UnshotPowerRgb(patch, root));
}

Rgb Solver::SettleShot(const Rgb& shot, const Rgb& delivered) {
  Rgb excess{0, 0, 0};
  for (int c = 0; c < kChannels; ++c) {
    double gain = gain_[c].load(std::memory_order_relaxed), next;
    do {
      next = gain + delivered[c] - shot[c];
      excess[c] = std::max(0.0, next);
    } while (!gain_[c].compare_exchange_weak(gain, std::min(0.0, next), std::memory_order_relaxed));
  }
  return excess;
}

void Solver::Owe(int patch, const Rgb& excess) {
  if (!(excess[0] > 0 || excess[1] > 0 || excess[2] > 0)) return;
  ++debts_[patch];
  for (int c = 0; c < kChannels; ++c) {
    overdelivered_[patch][c] += excess[c];
    owed_[patch][c] += excess[c];
  }
}

void Solver::RepayDebt(int patch, Element* root) {
  Rgb& owed = owed_[patch];
  if (!(owed[0] > 0 || owed[1] > 0 || owed[2] > 0)) return;
  Flush(patch, root);  // every level then holds all of its light
  const Rgb power = UnshotPowerRgb(patch, root);
  double keep[kChannels];
  bool any = false;
  for (int c = 0; c < kChannels; ++c) {
    keep[c] = 1;
    if (!(owed[c] > 0) || !(power[c] > 0)) continue;
    if (owed[c] < power[c]) {  // repaid in full
      keep[c] = 1 - owed[c] / power[c];
      owed[c] = 0;
    } else {  // all of this channel's light goes, the rest stays owed
      keep[c] = 0;
      owed[c] -= power[c];
    }
    any = true;
  }
  if (!any) return;
  // Every coefficient of every level; each leaf's unshot energy (its squared norm, channels
  // summed) recomputed, and each parent's summed from its children's after them.
  const ElementLayout& l = layout(patch);
  const int n = l.count();
  std::vector<std::pair<Element*, bool>> stack = {{root, false}};  // (element, children done)
  while (!stack.empty()) {
    auto [e, children_done] = stack.back();
    if (!e->IsLeaf() && !children_done) {
      stack.back().second = true;
      for (int c = 0; c < kChildren; ++c) stack.push_back({l.Child(e, c), false});
      continue;
    }
    stack.pop_back();
    float* u = l.Unshot(e);
    for (int c = 0; c < kChannels; ++c)
      for (int j = 0; j < n; ++j) u[c * n + j] = static_cast<float>(u[c * n + j] * keep[c]);
    double energy = 0;
    if (e->IsLeaf()) {
      energy = SquaredNorm(u, kChannels * n);
    } else {
      for (int c = 0; c < kChildren; ++c) energy += l.Child(e, c)->unshot_energy;
    }
    e->unshot_energy = static_cast<float>(energy);
  }
}

void Solver::RecordIncident(int receiver, const Rgb& incident) {
  for (int c = 0; c < kChannels; ++c)
    absorbed_[receiver][c] += (1 - reflectance_[receiver][c]) * incident[c];
}

std::vector<SurfaceResult> Solver::SurfaceResults() const {
  std::vector<SurfaceResult> out;
  out.reserve(scene_.surfaces.size());
  for (const Surface& s : scene_.surfaces) {
    SurfaceResult r;
    r.name = s.name;
    for (int i = s.first_patch; i < s.first_patch + s.patch_count; ++i) {
      const ElementLayout& l = layout(i);
      const double sqrt_a = std::sqrt(geometry_[i].area);
      const float* b = l.B(roots_[i]);
      const float* u = l.Unshot(roots_[i]);
      r.area += geometry_[i].area;
      for (int c = 0; c < kChannels; ++c) {
        r.radiosity[c] += b[c * l.count()] * sqrt_a;  // integral of B over the patch
        r.unshot[c] += u[c * l.count()] * sqrt_a - owed_[i][c];
      }
      const HierarchyCounts hc = CountHierarchy(roots_[i], l);
      r.elements += hc.elements;
      r.leaves += hc.leaves;
    }
    for (int c = 0; c < kChannels; ++c) r.radiosity[c] /= r.area;
    out.push_back(r);
  }
  return out;
}

EnergyAccount Solver::Energy() const {
  EnergyAccount e;
  e.emitted = emitted_rgb_;
  for (int i = 0; i < patch_count(); ++i) {
    const Rgb u = UnshotPowerRgb(i, roots_[i]);
    for (int c = 0; c < kChannels; ++c) {
      e.absorbed[c] += absorbed_[i][c];
      e.unshot[c] += u[c] - owed_[i][c];
      e.overdelivered[c] += overdelivered_[i][c];
      e.owed[c] += owed_[i][c];
    }
    e.debts += debts_[i];
  }
  return e;
}

HierarchyCounts Solver::Counts() const {
  HierarchyCounts total;
  for (int i = 0; i < patch_count(); ++i) {
    const HierarchyCounts c = CountHierarchy(roots_[i], layout(i));
    total.elements += c.elements;
    total.leaves += c.leaves;
  }
  return total;
}

Rgb Solver::RadiosityAt(int patch, double s, double t) const {
  const ElementLayout& l = layout(patch);
  const PatchGeometry& g = geometry_[patch];
  const Element* leaf = FindLeaf(roots_[patch], g.shape, l, s, t);
  double es, et, psi[kMaxBasis];
  PatchToElement(*leaf, s, t, &es, &et);
  l.basis().Evaluate(es, et, psi);
  const double inv_sqrt_a = 1.0 / std::sqrt(ElementFrame(g, *leaf).area);
  const float* b = l.B(leaf);
  Rgb out{0, 0, 0};
  for (int c = 0; c < kChannels; ++c) {
    double v = 0;
    for (int j = 0; j < l.count(); ++j) v += psi[j] * b[c * l.count() + j];
    out[c] = v * inv_sqrt_a;
  }
  return out;
}

}  // namespace hrad
