// Trace file encoding and decoding: see trace_file.h.
#include "bench/trace_file.h"

#include <fstream>
#include <sstream>

#include "solver/sync.h"

namespace hrad {
namespace {

constexpr const char* kMagic = "HRADTRACE 1";
constexpr size_t kWriteBlock = size_t{1} << 15;  // events converted and written at once

const char* KindName(TraceKind k) {
  switch (k) {
    case TraceKind::kPhase:
      return "phase";
    case TraceKind::kLock:
      return "lock";
    case TraceKind::kIdle:
      return "idle";
    case TraceKind::kTransfer:
      return "transfer";
    case TraceKind::kShot:
      return "shot";
    case TraceKind::kLure:
      return "lure";
    case TraceKind::kBarrier:
      return "barrier";
  }
  return "?";
}

}  // namespace

uint64_t WriteTrace(std::ostream& out, const std::vector<std::unique_ptr<TraceBuffer>>& buffers,
                    const nlohmann::json& run) {
  nlohmann::json header = run;
  header["format"] = "hrad trace";
  header["version"] = 1;
  header["event_bytes"] = sizeof(TraceEvent);
  header["layout"] =
      "start u64, mid u64, end u64, a u32, b u32, kind u8, code u8, worker u16, reserved u32; "
      "little-endian; TSC cycles";
  nlohmann::json kinds = nlohmann::json::object();
  for (int k = 1; k <= 7; ++k) kinds[std::to_string(k)] = KindName(static_cast<TraceKind>(k));
  header["kinds"] = kinds;
  header["meaning"] = {
      {"phase", "[start, end) in phase `code` (phases[code]); waits inside it included"},
      {"lock",
       "requested at start, acquired at mid, released at end; code: lock_classes[code]; "
       "a: the mutex, numbered in the order first traced; reserved: 1 if taken by try_lock"},
      {"idle",
       "waiting for a task, [start, end); a lock's re-acquisition inside it is its own "
       "lock event"},
      {"transfer",
       "emitter patch a into receiver patch b, [start, end); code 0 whole, 1 a split "
       "transfer's top, 2 one of its element pairs"},
      {"shot", "emitter a selected (code 0) or finished (code 1) at start = end"},
      {"lure", "a lure made for receiver b from emitter a at start = end"},
      {"barrier", "waiting at the final barrier, [start, end)"}};
  nlohmann::json phases = nlohmann::json::array(), classes = nlohmann::json::array();
  for (int p = 0; p < kPhases; ++p) phases.push_back(PhaseName(static_cast<Phase>(p)));
  for (int c = 0; c < kLockClasses; ++c)
    classes.push_back(LockClassName(static_cast<LockClass>(c)));
  header["phases"] = phases;
  header["lock_classes"] = classes;
  size_t total = 0;
  uint64_t dropped = 0;
  for (const auto& b : buffers) dropped += b->dropped();
  header["dropped_events"] = dropped;  // past the memory limit: the trace is cut short
  header["complete"] = dropped == 0;
  nlohmann::json per_worker = nlohmann::json::array();
  std::map<std::string, size_t> per_kind;
  for (const auto& b : buffers) {
    per_worker.push_back(b->size());
    total += b->size();
    uint64_t by_kind[256] = {};
    b->ForEach([&](const TraceEvent& e) { ++by_kind[static_cast<uint8_t>(e.kind)]; });
    for (int k = 0; k < 256; ++k)
      if (by_kind[k] > 0) per_kind[KindName(static_cast<TraceKind>(k))] += by_kind[k];
  }
  header["workers"] = buffers.size();
  header["events"] = total;
  header["events_per_worker"] = per_worker;
  header["events_per_kind"] = per_kind;
  const std::string head = std::string(kMagic) + "\n" + header.dump() + "\n";
  out.write(head.data(), static_cast<std::streamsize>(head.size()));
  // Each buffer's records as the file's events, a block at a time (no copy of the trace).
  std::vector<TraceEvent> block;
  block.reserve(kWriteBlock);
  auto flush = [&] {
    out.write(reinterpret_cast<const char*>(block.data()),
              static_cast<std::streamsize>(block.size() * sizeof(TraceEvent)));
    block.clear();
  };
  for (const auto& b : buffers)
    b->ForEach([&](const TraceEvent& e) {
      block.push_back(e);
      if (block.size() == kWriteBlock) flush();
    });
  flush();
  return head.size() + total * sizeof(TraceEvent);
}

std::string EncodeTrace(const std::vector<std::unique_ptr<TraceBuffer>>& buffers,
                        const nlohmann::json& run) {
  std::ostringstream out;
  WriteTrace(out, buffers, run);
  return std::move(out).str();
}

std::optional<Trace> ReadTrace(const std::string& path, std::string* why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *why = path + ": cannot read";
    return std::nullopt;
  }
  std::string magic, line;
  if (!std::getline(in, magic) || magic != kMagic) {
    *why = path + ": not an hrad trace (first line is not '" + kMagic + "')";
    return std::nullopt;
  }
  Trace t;
  try {
    if (!std::getline(in, line)) throw std::runtime_error("no header line");
    t.header = nlohmann::json::parse(line);
  } catch (const std::exception& e) {
    *why = path + ":2: bad header: " + e.what();
    return std::nullopt;
  }
  const uint64_t n = t.header.value("events", uint64_t{0});
  if (t.header.value("event_bytes", 0) != static_cast<int>(sizeof(TraceEvent)) ||
      n > (1ULL << 34)) {
    *why = path + ": header says " + std::to_string(t.header.value("event_bytes", 0)) +
           "-byte events, " + std::to_string(n) + " of them: not this format";
    return std::nullopt;
  }
  // Read straight into the events (a trace can be gigabytes: no second copy).
  const std::streampos at = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streampos size = in.tellg();
  const uint64_t bytes = at >= 0 && size >= at ? static_cast<uint64_t>(size - at) : 0;
  if (bytes != n * sizeof(TraceEvent)) {
    *why = path + ": " + std::to_string(bytes) + " bytes of events, the header says " +
           std::to_string(n) + " x " + std::to_string(sizeof(TraceEvent)) + " (cut short?)";
    return std::nullopt;
  }
  in.seekg(at);
  t.events.resize(n);
  if (n > 0 && !in.read(reinterpret_cast<char*>(t.events.data()),
                        static_cast<std::streamsize>(bytes))) {
    *why = path + ": cannot read its events";
    return std::nullopt;
  }
  return t;
}

}  // namespace hrad
