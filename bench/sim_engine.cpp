// The discrete-event core: see sim_engine.h.
#include "bench/sim_engine.h"

#include <algorithm>
#include <stdexcept>

namespace hrad {

SimEngine::SimEngine(int procs, const SimMachine& machine, bool lures)
    : procs_(procs), machine_(machine), lures_(lures) {}

void SimEngine::Add(int proc, Item item) {
  Proc& p = procs_[proc];
  if (p.in_call)
    p.added.push_back(item);
  else
    p.program.push_back(item);
}

void SimEngine::Ops(int proc, const SimOps* ops, bool receive) {
  if (ops->empty()) return;
  Item i;
  i.step = Step::kOps;
  i.cur = ops->data(), i.end = ops->data() + ops->size(), i.receive = receive;
  Add(proc, i);
}
void SimEngine::Compute(int proc, uint64_t cycles) {
  if (cycles == 0) return;
  Item i;
  i.step = Step::kOp;
  i.op.kind = SimOpKind::kCompute, i.op.cycles = cycles;
  Add(proc, i);
}
void SimEngine::Acquire(int proc, uint32_t mutex, LockClass c) {
  Item i;
  i.step = Step::kOp;
  i.op.kind = SimOpKind::kAcquire, i.op.mutex = mutex, i.op.lock_class = static_cast<uint8_t>(c);
  Add(proc, i);
}
void SimEngine::Release(int proc, uint32_t mutex, LockClass c) {
  Item i;
  i.step = Step::kOp;
  i.op.kind = SimOpKind::kRelease, i.op.mutex = mutex, i.op.lock_class = static_cast<uint8_t>(c);
  Add(proc, i);
}
void SimEngine::Then(int proc, int tag, int64_t arg) {
  Item i;
  i.step = Step::kCall;
  i.tag = tag, i.arg = arg;
  Add(proc, i);
}
void SimEngine::ReleaseAndWait(int proc, uint32_t mutex, LockClass c, int condition) {
  Item i;
  i.step = Step::kWait;
  i.tag = condition;
  i.op.kind = SimOpKind::kRelease, i.op.mutex = mutex, i.op.lock_class = static_cast<uint8_t>(c);
  Add(proc, i);
}
void SimEngine::Arrive(int proc, int barrier) {
  Item i;
  i.step = Step::kArrive;
  i.tag = barrier;
  Add(proc, i);
}

void SimEngine::NotifyAll(int proc, int condition) {
  if (condition >= static_cast<int>(conditions_.size()) || conditions_[condition].empty()) return;
  for (int q : conditions_[condition]) {
    Proc& w = procs_[q];
    w.blocked = false;
    const uint64_t wake = std::max(w.since, procs_[proc].now + Handoff());
    counts_.idle += wake - w.since;
    w.now = wake;
    Ready(q);
  }
  conditions_[condition].clear();
  // The notifier's futex wake: the task manager's wake cost, as a step of its own.
  const int tm = static_cast<int>(LockClass::kTaskManager);
  if (machine_.wake_cycles[tm] > 0) {
    counts_.wake[tm] += machine_.wake_cycles[tm];
    Item i;
    i.step = Step::kOp;
    i.op.kind = SimOpKind::kCompute, i.op.cycles = machine_.wake_cycles[tm];
    i.op.mark = 1;  // counted as wake, not compute
    Add(proc, i);
  }
}

uint64_t SimEngine::Handoff() {
  const std::vector<uint64_t>& q = machine_.handoff_quantiles;
  if (q.empty()) return machine_.handoff_cycles;
  uint64_t z = (draw_ += 0x9e3779b97f4a7c15ULL);  // SplitMix64
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return q[z % q.size()];
}

SimEngine::Mutex& SimEngine::MutexFor(uint32_t id) {
  if (id >= mutexes_.size()) mutexes_.resize(id + 1);
  return mutexes_[id];
}

uint64_t SimEngine::Migration(Mutex& m, int proc, uint8_t c) {
  if (c >= kLockClasses) return 0;
  const uint64_t cost = (m.last >= 0 && m.last != proc ? machine_.migration_cycles[c] : 0) +
                        (procs() > 1 ? machine_.shared_cycles[c] : 0);
  m.last = proc;
  counts_.migration[c] += cost;
  return cost;
}

int SimEngine::DoAcquire(int proc, const SimOp& op, bool receive, bool retry) {
  Mutex& m = MutexFor(op.mutex);
  Proc& p = procs_[proc];
  if (m.owner < 0) {
    m.owner = proc;
    if (!retry) ++counts_.acquisitions[op.lock_class];
    const uint64_t cost = Migration(m, proc, op.lock_class);
    p.now += cost;
    return cost > 0 ? 2 : 1;
  }
  if (m.owner == proc) throw std::logic_error("simulate: a processor re-acquires its own lock");
  // The receive protocol's try_lock (traced as one) failed: a lure, no wait.
  if (receive && lures_ && op.mark == 1 && op.lock_class == static_cast<uint8_t>(LockClass::kReceiver)) {
    p.lured.push_back(op.mutex);
    ++counts_.lures;
    return 1;
  }
  if (!retry) ++counts_.acquisitions[op.lock_class], ++counts_.contended[op.lock_class];
  m.waiters.push_back(proc);
  p.blocked = true;
  p.since = p.now;
  return 0;
}

uint64_t SimEngine::DoRelease(int proc, const SimOp& op) {
  Proc& p = procs_[proc];
  if (op.lock_class == static_cast<uint8_t>(LockClass::kReceiver)) {
    const auto it = std::find(p.lured.begin(), p.lured.end(), op.mutex);
    if (it != p.lured.end()) {
      p.lured.erase(it);
      return 0;
    }
  }
  Mutex& m = MutexFor(op.mutex);
  if (m.owner != proc) throw std::logic_error("simulate: a release of a lock not held");
  m.owner = -1;
  const uint64_t released = p.now;
  // On a shared machine every release costs the releaser its class's release cycles.
  const uint64_t shared =
      procs() > 1 && op.lock_class < kLockClasses ? machine_.release_cycles[op.lock_class] : 0;
  if (shared > 0) {
    counts_.migration[op.lock_class] += shared;
    p.now += shared;
  }
  if (m.waiters.empty()) return shared;
  // Free now; the longest waiter tries again once woken (an arrival meanwhile barges in).
  const int q = m.waiters.front();
  m.waiters.pop_front();
  Proc& w = procs_[q];
  w.blocked = false;
  const uint64_t at = std::max(w.since, released + Handoff());
  counts_.lock_wait[op.lock_class] += at - w.since;
  w.now = at;
  Item again;
  again.step = Step::kOp;
  again.op = op;
  again.op.kind = SimOpKind::kAcquire;
  again.op.mark = 0;  // a blocking acquisition (a failed try_lock never waits)
  again.retry = true;
  w.program.push_front(again);
  Ready(q);
  const uint64_t wake = op.lock_class < kLockClasses ? machine_.wake_cycles[op.lock_class] : 0;
  counts_.wake[op.lock_class] += wake;
  p.now += wake;
  return shared + wake;
}

void SimEngine::Advance(int proc, SimProtocol& protocol) {
  Proc& p = procs_[proc];
  while (!p.program.empty()) {
    Item& it = p.program.front();
    switch (it.step) {
      case Step::kOps:
      case Step::kOp: {
        const bool single = it.step == Step::kOp;
        while (single || it.cur < it.end) {
          const SimOp& op = single ? it.op : *it.cur;
          const bool receive = it.receive;
          if (!single) ++it.cur;
          bool stop = false;
          switch (op.kind) {
            case SimOpKind::kCompute:
              p.now += op.cycles;
              if (op.mark == 0) counts_.compute += op.cycles;  // mark 1: a notify's wake
              stop = op.cycles > 0;
              break;
            case SimOpKind::kAcquire: {
              const int got = DoAcquire(proc, op, receive, single && it.retry);
              if (got == 0) {
                if (single || it.cur == it.end) p.program.pop_front();
                return;  // blocked: resumed by the release that hands it the lock
              }
              stop = got == 2;  // its clock moved: back in time order
              break;
            }
            case SimOpKind::kRelease:
              stop = DoRelease(proc, op) > 0;  // its clock moved: back in time order
              break;
            case SimOpKind::kMark:
              break;
          }
          if (single) {
            p.program.pop_front();
            if (stop) return Ready(proc);
            break;
          }
          if (stop) {
            if (it.cur == it.end) p.program.pop_front();
            return Ready(proc);
          }
        }
        if (!single && !p.program.empty() && &p.program.front() == &it && it.cur == it.end)
          p.program.pop_front();
        break;
      }
      case Step::kCall: {
        const int tag = it.tag;
        const int64_t arg = it.arg;
        p.program.pop_front();
        p.in_call = true;
        protocol.Call(*this, proc, tag, arg);
        p.in_call = false;
        p.program.insert(p.program.begin(), p.added.begin(), p.added.end());
        p.added.clear();
        break;
      }
      case Step::kWait: {
        const int c = it.tag;
        const SimOp op = it.op;  // the mutex released as the wait begins
        p.program.pop_front();
        DoRelease(proc, op);
        if (c >= static_cast<int>(conditions_.size())) conditions_.resize(c + 1);
        conditions_[c].push_back(proc);
        p.blocked = true;
        p.since = p.now;
        return;
      }
      case Step::kArrive: {
        const int b = it.tag;
        p.program.pop_front();
        if (b >= static_cast<int>(barriers_.size())) barriers_.resize(b + 1);
        std::vector<int>& arrived = barriers_[b];
        arrived.push_back(proc);
        p.since = p.now;
        if (static_cast<int>(arrived.size()) < procs()) {
          p.blocked = true;
          return;
        }
        // The last to arrive (the latest: events run in time order) lets everyone go.
        for (int q : arrived) {
          Proc& w = procs_[q];
          const uint64_t go = q == proc ? p.now : p.now + machine_.wakeup_cycles;
          counts_.idle += go - w.since;
          w.now = go;
          w.blocked = false;
          if (q != proc) Ready(q);
        }
        arrived.clear();
        break;
      }
    }
  }
}

uint64_t SimEngine::Run(SimProtocol& protocol) {
  for (int i = 0; i < procs(); ++i) {
    procs_[i].in_call = true;
    protocol.Start(*this, i);
    procs_[i].in_call = false;
    procs_[i].program.assign(procs_[i].added.begin(), procs_[i].added.end());
    procs_[i].added.clear();
    Ready(i);
  }
  std::vector<uint64_t> finished(procs(), 0);
  std::vector<bool> done(procs(), false);
  while (!ready_.empty()) {
    const auto [t, proc] = ready_.top();
    ready_.pop();
    Proc& p = procs_[proc];
    if (p.blocked || t != p.now || done[proc]) continue;  // a stale entry
    Advance(proc, protocol);
    if (!p.blocked && p.program.empty()) {
      done[proc] = true;
      finished[proc] = p.now;
    }
  }
  uint64_t end = 0;
  for (int i = 0; i < procs(); ++i) {
    if (!done[i])
      throw std::logic_error("simulate: processor " + std::to_string(i) +
                             " never finished (the protocol left it waiting)");
    end = std::max(end, finished[i]);
  }
  for (int i = 0; i < procs(); ++i) counts_.final_barrier += end - finished[i];
  return end;
}

}  // namespace hrad
