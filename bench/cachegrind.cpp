// valgrind's command line and cachegrind.out's summary line.
#include "bench/cachegrind.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "bench/topology.h"

namespace hrad {
namespace {

bool PowerOfTwo(int64_t x) { return x > 0 && (x & (x - 1)) == 0; }

// "--D1=32768,8,64" when cachegrind can simulate that geometry (power-of-two sets and lines).
std::string CacheArg(const char* name, const CacheGeometry& g) {
  if (g.size_bytes <= 0 || g.associativity <= 0 || g.line_bytes <= 0) return "";
  const int64_t way_bytes = static_cast<int64_t>(g.associativity) * g.line_bytes;
  if (g.size_bytes % way_bytes != 0 || !PowerOfTwo(g.size_bytes / way_bytes) ||
      !PowerOfTwo(g.line_bytes))
    return "";
  return std::string("--") + name + "=" + std::to_string(g.size_bytes) + "," +
         std::to_string(g.associativity) + "," + std::to_string(g.line_bytes);
}

std::string FindInPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

}  // namespace

CachegrindSetup FindCachegrind() {
  CachegrindSetup s;
  s.valgrind = FindInPath("valgrind");
  if (s.valgrind.empty()) {
    s.why = "valgrind is not installed (Debian: apt-get install valgrind)";
    return s;
  }
  s.available = true;
  const HostCaches host = HostCacheGeometry();
  const std::pair<const char*, const CacheGeometry*> caches[] = {
      {"I1", &host.l1i}, {"D1", &host.l1d}, {"LL", &host.last_level}};
  for (const auto& [name, g] : caches) {
    const std::string arg = CacheArg(name, *g);
    if (!arg.empty()) s.cache_args.push_back(arg);
    s.caches[name] = {{"size_bytes", g->size_bytes},
                      {"associativity", g->associativity},
                      {"line_bytes", g->line_bytes},
                      {"from", arg.empty() ? "cachegrind's default" : "hwloc"}};
  }
  return s;
}

std::vector<std::string> CachegrindCommand(const CachegrindSetup& setup,
                                           const std::string& out_file,
                                           const std::vector<std::string>& program) {
  std::vector<std::string> cmd = {setup.valgrind, "--tool=cachegrind", "--cache-sim=yes",
                                  "--cachegrind-out-file=" + out_file};
  cmd.insert(cmd.end(), setup.cache_args.begin(), setup.cache_args.end());
  cmd.insert(cmd.end(), program.begin(), program.end());
  return cmd;
}

std::optional<nlohmann::json> ParseCachegrindOut(const std::string& path, std::string* why) {
  std::ifstream in(path);
  if (!in) {
    *why = "no cachegrind output at " + path;
    return std::nullopt;
  }
  std::vector<std::string> events;
  std::vector<double> totals;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string head, w;
    words >> head;
    if (head == "events:") {
      while (words >> w) events.push_back(w);
    } else if (head == "summary:") {
      totals.clear();
      while (words >> w) totals.push_back(std::atof(w.c_str()));
    }
  }
  std::map<std::string, double> n;
  for (size_t i = 0; i < events.size() && i < totals.size(); ++i) n[events[i]] = totals[i];
  for (const char* e : {"Ir", "I1mr", "Dr", "D1mr", "DLmr", "Dw", "D1mw", "DLmw"})
    if (!n.count(e)) {
      *why = std::string("cachegrind output without ") + e + " (was --cache-sim=yes given?)";
      return std::nullopt;
    }
  const double data = n["Dr"] + n["Dw"], d1_miss = n["D1mr"] + n["D1mw"];
  const double ll_miss = n["DLmr"] + n["DLmw"];
  nlohmann::json j = {
      {"simulated", true},         {"tool", "valgrind --tool=cachegrind --cache-sim=yes"},
      {"data_accesses", data},     {"d1_misses", d1_miss},
      {"ll_data_misses", ll_miss}, {"instructions", n["Ir"]}};
  j["d1_hit_rate"] = data > 0 ? 1 - d1_miss / data : 0.0;
  j["ll_hit_rate"] = d1_miss > 0 ? 1 - ll_miss / d1_miss : 1.0;  // of what reached LL
  j["l1_or_ll_hit_rate"] = data > 0 ? 1 - ll_miss / data : 0.0;
  j["i1_hit_rate"] = n["Ir"] > 0 ? 1 - n["I1mr"] / n["Ir"] : 0.0;
  return j;
}

}  // namespace hrad
