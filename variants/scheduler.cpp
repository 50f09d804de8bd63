// The paper's emitter policy, which the schedulers share unless they say otherwise, and the
// transfer every transfer-level scheduler runs.
#include "variants/scheduler.h"

#include <algorithm>

namespace hrad {

void RunTransfer(SharedState& state, Worker& w, const Task& task) {
  Solver& core = state.core();
  Element* copy = w.copy->For(task.emitter, task.shot, core.root(task.emitter), w.ctx, w.copies);
  state.Receive(task.emitter, copy, task.receiver, w);  // never refused: see the schedulers
  ++w.counters->tasks;
}

int Scheduler::PickEmitter(SharedState& state, const Eligible& eligible,
                           const std::vector<int>& shooting) {
  const int e = state.list().Top(eligible);
  if (e < 0) return -1;
  // Nearly sequential order: a surface far weaker than one still being shot would be shot
  // too early (the strong one's light has not arrived yet) and shot again later; wait for
  // in-flight work instead, unless there is none.
  double strongest = 0;  // keys of surfaces being shot are their power before the shot
  for (int s : shooting) strongest = std::max(strongest, state.list().Key(s));
  if (!shooting.empty() && state.list().Key(e) < kOrderShare * strongest) return -1;
  return e;
}

int Scheduler::LikelyNextEmitter(SharedState& state, const Eligible& eligible) {
  return state.list().Top(eligible);
}

}  // namespace hrad
