// The trace file of `hrad solve … --trace FILE` (solver/trace.h records it):
//
//   line 1   "HRADTRACE 1"
//   line 2   one JSON object: what the events mean (kinds, phases, lock classes by code,
//            the event layout), the run (variant, threads, scene, patches, TSC rate,
//            begin and end cycles), the event count per worker and per kind
//   then     the events, 40 bytes each, worker by worker, each worker's in the order
//            recorded: start u64, mid u64, end u64, a u32, b u32, kind u8, code u8,
//            worker u16, reserved u32; little-endian; times in TSC cycles
//
// Compact (office-floor's 2-thread solve: ~40 bytes per lock operation and phase switch)
// and read back whole by ReadTrace.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "solver/trace.h"

namespace hrad {

// Writes the file to `out`, the events straight from the buffers' chunks (a 1.3 GB trace is
// not held in memory twice); returns the bytes written. `run` (variant, threads, scene, …)
// joins the header's JSON.
uint64_t WriteTrace(std::ostream& out, const std::vector<std::unique_ptr<TraceBuffer>>& buffers,
                    const nlohmann::json& run);
// The same bytes as a string.
std::string EncodeTrace(const std::vector<std::unique_ptr<TraceBuffer>>& buffers,
                        const nlohmann::json& run);

struct Trace {
  nlohmann::json header;
  std::vector<TraceEvent> events;  // worker by worker
};
// Null (and `why`) when the file is not a whole trace of this format.
std::optional<Trace> ReadTrace(const std::string& path, std::string* why);

}  // namespace hrad
