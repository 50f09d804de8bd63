// Sweep config parsing and validation.
//
// Top level: "description", "matrix" (an object or a list of them) and any matrix key as a
// default for every matrix. Matrix keys: the dimensions "scenes", "solve" (an object or a
// list of them), "variants", "threads", "lazy_copy", "lures", "arena", "queue",
// "scheduler", "batches", "pin", "order_seed" (each a value or a list), and "repetitions",
// "time_limit_seconds", "cachegrind", "cachegrind_time_limit_seconds", "extra_args".
#include "bench/sweep_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bench/harness_probe.h"
#include "scenes/builtin.h"
#include "scenes/json_locator.h"
#include "variants/registry.h"
#include "variants/variant.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::set<std::string> kMatrixKeys = {"scenes",
                                           "solve",
                                           "variants",
                                           "threads",
                                           "lazy_copy",
                                           "lures",
                                           "arena",
                                           "queue",
                                           "scheduler",
                                           "batches",
                                           "pin",
                                           "order_seed",
                                           "repetitions",
                                           "time_limit_seconds",
                                           "cachegrind",
                                           "cachegrind_time_limit_seconds",
                                           "extra_args",
                                           "name"};
const std::set<std::string> kSolveKeys = {"order",       "epsilon",       "min_area",
                                          "convergence", "oracle",        "max_elements",
                                          "max_shots",   "force_effects", "cull",
                                          "receiver_detail", "sibling_share"};

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

SweepMatrix Defaults() {
  SweepMatrix m;
  m.solves = {json::object()};
  m.threads = {1};
  m.lazy_copy = {"on"};
  m.lures = {"on"};
  m.arena = {"thread"};
  m.queue = {"optimized"};
  m.scheduler = {"paper"};
  m.batches = {"on"};
  m.pin = {"none"};
  m.order_seed = {0};
  return m;
}

class Parser {
 public:
  Parser(std::string_view text, std::string source, std::string base_dir, int nproc)
      : locator_(text), source_(std::move(source)), base_dir_(std::move(base_dir)), nproc_(nproc) {}

  [[noreturn]] void Fail(const std::string& pointer, const std::string& message) const {
    const JsonLocator::Position p = locator_.ValueAt(pointer);
    std::string where = source_;
    if (p.line > 0) where += ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
    throw SweepConfigError(where + ": " + (pointer.empty() ? "/" : pointer) + ": " + message);
  }

  SweepConfig Parse(const json& root) {
    if (!locator_.duplicates().empty()) {
      const JsonLocator::Duplicate& d = locator_.duplicates().front();
      Fail(JsonPointerChild(d.object, d.key), "key given twice");
    }
    if (!root.is_object()) Fail("", "expected an object");
    SweepConfig config;
    config.source = source_;
    SweepMatrix defaults = Defaults();
    std::set<std::string> given_defaults;
    for (const auto& [key, value] : root.items()) {
      const std::string p = JsonPointerChild("", key);
      if (key == "description") {
        if (!value.is_string()) Fail(p, "expected a string");
        config.description = value.get<std::string>();
      } else if (key == "matrix") {
        continue;  // after the defaults
      } else if (kMatrixKeys.count(key) && key != "name") {
        ParseKey(key, value, p, &defaults);
        given_defaults.insert(key);
      } else {
        Fail(p, "unknown key (keys: description, matrix, or any matrix key: " +
                    Join({kMatrixKeys.begin(), kMatrixKeys.end()}) + ")");
      }
    }
    std::vector<std::pair<std::string, const json*>> entries;
    if (!root.contains("matrix")) {
      entries.push_back({"", nullptr});
    } else if (root["matrix"].is_object()) {
      entries.push_back({"/matrix", &root["matrix"]});
    } else if (root["matrix"].is_array() && !root["matrix"].empty()) {
      for (size_t i = 0; i < root["matrix"].size(); ++i)
        entries.push_back({JsonPointerChild("/matrix", i), &root["matrix"][i]});
    } else {
      Fail("/matrix", "expected an object or a non-empty list of objects");
    }
    for (const auto& [pointer, entry] : entries) {
      SweepMatrix m = defaults;
      m.pointer = pointer;
      std::set<std::string> given = given_defaults;
      if (entry) {
        if (!entry->is_object()) Fail(pointer, "expected an object");
        for (const auto& [key, value] : entry->items()) {
          const std::string p = JsonPointerChild(pointer, key);
          if (!kMatrixKeys.count(key))
            Fail(p, "unknown key (matrix keys: " + Join({kMatrixKeys.begin(), kMatrixKeys.end()}) +
                        ")");
          if (key == "name") {
            if (!value.is_string()) Fail(p, "expected a string");
            continue;
          }
          ParseKey(key, value, p, &m);
          given.insert(key);
        }
      }
      if (!given.count("scenes")) Fail(pointer, "no \"scenes\" (here or at the top level)");
      if (!given.count("variants")) Fail(pointer, "no \"variants\" (here or at the top level)");
      // Every scheduler must schedule every variant of its matrix (sequential has none).
      for (const std::string& s : m.scheduler)
        for (const std::string& v : m.variants)
          if (v != "sequential")
            if (const std::string why = SchedulerRefuses(s, v); !why.empty())
              Fail(JsonPointerChild(pointer, "scheduler"), why);
      config.matrices.push_back(std::move(m));
    }
    json normalized = json::array();
    for (const SweepMatrix& m : config.matrices)
      normalized.push_back({{"scenes", m.scene_args},
                            {"solve", m.solves},
                            {"variants", m.variants},
                            {"threads", m.threads},
                            {"lazy_copy", m.lazy_copy},
                            {"lures", m.lures},
                            {"arena", m.arena},
                            {"queue", m.queue},
                            {"scheduler", m.scheduler},
                            {"batches", m.batches},
                            {"pin", m.pin},
                            {"order_seed", m.order_seed},
                            {"extra_args", m.extra_args},
                            {"repetitions", m.repetitions},
                            {"time_limit_seconds", m.time_limit_seconds},
                            {"cachegrind", m.cachegrind},
                            {"cachegrind_time_limit_seconds", m.cachegrind_time_limit_seconds}});
    config.normalized = normalized;
    config.hash = HashHex(normalized.dump());
    return config;
  }

 private:
  // A value or a list of values, each checked by `one`.
  template <typename T, typename One>
  std::vector<T> List(const json& value, const std::string& p, One one) {
    std::vector<T> out;
    if (!value.is_array()) {
      one(value, p, &out);
    } else {
      if (value.empty()) Fail(p, "expected a non-empty list");
      for (size_t i = 0; i < value.size(); ++i) one(value[i], JsonPointerChild(p, i), &out);
    }
    return out;
  }

  std::vector<std::string> Names(const json& value, const std::string& p,
                                 const std::vector<std::string>& allowed) {
    return List<std::string>(
        value, p, [&](const json& v, const std::string& q, std::vector<std::string>* out) {
          if (!v.is_string()) Fail(q, "expected a string (one of " + Join(allowed) + ")");
          if (std::find(allowed.begin(), allowed.end(), v.get<std::string>()) == allowed.end())
            Fail(q, "unknown value '" + v.get<std::string>() + "' (one of " + Join(allowed) + ")");
          out->push_back(v.get<std::string>());
        });
  }

  std::vector<std::string> OnOff(const json& value, const std::string& p) {
    return List<std::string>(
        value, p, [&](const json& v, const std::string& q, std::vector<std::string>* out) {
          if (v.is_boolean())
            out->push_back(v.get<bool>() ? "on" : "off");
          else if (v == "on" || v == "off")
            out->push_back(v.get<std::string>());
          else
            Fail(q, "expected \"on\", \"off\", true or false");
        });
  }

  // 1-based thread counts: 2, "nproc", "1..nproc", "1..4", or a list of those.
  void Threads(const json& v, const std::string& q, std::vector<int>* out) {
    if (v.is_number_integer()) {
      const int64_t n = v.get<int64_t>();
      if (n < 1 || n > 1024) Fail(q, "expected a positive integer (at most 1024)");
      out->push_back(static_cast<int>(n));
      return;
    }
    if (!v.is_string()) Fail(q, "expected a positive integer");
    auto count = [&](const std::string& s) -> int {
      if (s == "nproc") return nproc_;
      try {
        size_t used = 0;
        const int n = std::stoi(s, &used);
        if (used == s.size() && n >= 1 && n <= 1024) return n;
      } catch (const std::exception&) {
      }
      Fail(q, "expected a positive integer, \"nproc\" or a range \"1..nproc\", got '" + s + "'");
    };
    const std::string s = v.get<std::string>();
    const size_t dots = s.find("..");
    if (dots == std::string::npos) {
      out->push_back(count(s));
      return;
    }
    const int lo = count(s.substr(0, dots)), hi = count(s.substr(dots + 2));
    if (lo > hi) Fail(q, "empty range '" + s + "'");
    for (int n = lo; n <= hi; ++n) out->push_back(n);
  }

  json Solve(const json& v, const std::string& q) {
    if (!v.is_object()) Fail(q, "expected an object of solve options");
    for (const auto& [key, value] : v.items()) {
      const std::string p = JsonPointerChild(q, key);
      if (!kSolveKeys.count(key))
        Fail(p, "unknown solve option (options: " + Join({kSolveKeys.begin(), kSolveKeys.end()}) +
                    ")");
      if (key == "order") {
        if (!value.is_number_integer() || value < 1 || value > 3) Fail(p, "expected 1, 2 or 3");
      } else if (key == "epsilon") {
        if (!value.is_number() || !(value.get<double>() > 0) || !std::isfinite(value.get<double>()))
          Fail(p, "expected a positive number");
      } else if (key == "min_area") {
        if (!value.is_number() || !(value.get<double>() > 0 && value.get<double>() <= 1))
          Fail(p, "expected a number in (0, 1]");
      } else if (key == "convergence") {
        if (!value.is_number() || !(value.get<double>() >= 0 && value.get<double>() < 1))
          Fail(p, "expected a number in [0, 1)");
      } else if (key == "oracle") {
        if (value != "kernel" && value != "power") Fail(p, "expected \"kernel\" or \"power\"");
      } else if (key == "receiver_detail") {
        if (!value.is_number() || !(value.get<double>() >= 0 && value.get<double>() <= 1))
          Fail(p, "expected a number in [0, 1]");
      } else if (key == "sibling_share") {
        if (!value.is_number() || !(value.get<double>() >= 0 && value.get<double>() <= 100))
          Fail(p, "expected a number in [0, 100]");
      } else if (key == "max_elements" || key == "max_shots") {
        if (!value.is_number_integer() || value < 1) Fail(p, "expected a positive integer");
      } else if (!value.is_boolean()) {  // force_effects, cull
        Fail(p, "expected true or false");
      }
    }
    return v;
  }

  // A built-in spec (name and parameter names checked) or an existing scene file.
  void Scene(const json& v, const std::string& q, SweepMatrix* m) {
    if (!v.is_string() || v.get<std::string>().empty()) Fail(q, "expected a scene name or file");
    const std::string spec = v.get<std::string>();
    const std::string name = spec.substr(0, spec.find(':'));
    if (const BuiltinScene* b = FindBuiltinScene(name)) {
      if (const size_t colon = spec.find(':'); colon != std::string::npos) {
        std::stringstream params(spec.substr(colon + 1));
        std::string item;
        while (std::getline(params, item, ',')) {
          const std::string key = item.substr(0, item.find('='));
          const bool known = std::any_of(b->parameters.begin(), b->parameters.end(),
                                         [&](const SceneParameter& sp) { return sp.name == key; });
          if (item.find('=') == std::string::npos || !known)
            Fail(q, "scene '" + name + "' has no parameter '" + key + "' (see `hrad scenes`)");
        }
      }
      m->scenes.push_back(spec);
      m->scene_args.push_back(spec);
      return;
    }
    fs::path file(spec);
    if (file.is_relative()) file = fs::path(base_dir_) / file;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      std::vector<std::string> names;
      for (const BuiltinScene& b : BuiltinScenes()) names.push_back(b.name);
      Fail(q, "unknown scene '" + spec + "': not a built-in (" + Join(names) +
                  ") nor a file (relative paths are from the config's folder)");
    }
    m->scenes.push_back(spec);
    m->scene_args.push_back(fs::absolute(file).lexically_normal().string());
  }

  double PositiveNumber(const json& v, const std::string& p) {
    if (!v.is_number() || !(v.get<double>() > 0) || !std::isfinite(v.get<double>()))
      Fail(p, "expected a positive number");
    return v.get<double>();
  }

  void ParseKey(const std::string& key, const json& v, const std::string& p, SweepMatrix* m) {
    if (key == "scenes") {
      m->scenes.clear();
      m->scene_args.clear();
      if (!v.is_array())
        Scene(v, p, m);
      else if (v.empty())
        Fail(p, "expected a non-empty list");
      else
        for (size_t i = 0; i < v.size(); ++i) Scene(v[i], JsonPointerChild(p, i), m);
    } else if (key == "solve") {
      m->solves =
          List<json>(v, p, [&](const json& x, const std::string& q, std::vector<json>* out) {
            out->push_back(Solve(x, q));
          });
    } else if (key == "variants") {
      m->variants = Names(v, p, VariantRegistry::Names());
    } else if (key == "threads") {
      m->threads = List<int>(v, p, [&](const json& x, const std::string& q, std::vector<int>* out) {
        Threads(x, q, out);
      });
    } else if (key == "lazy_copy") {
      m->lazy_copy = OnOff(v, p);
    } else if (key == "lures") {
      m->lures = OnOff(v, p);
    } else if (key == "batches") {
      m->batches = OnOff(v, p);
    } else if (key == "arena" || key == "queue" || key == "pin") {
      auto ok = [&](const std::string& s) {
        ArenaKind a;
        QueueKind k;
        PinPolicy pp;
        return key == "arena"   ? ParseArena(s, &a)
               : key == "queue" ? ParseQueue(s, &k)
                                : ParsePin(s, &pp);
      };
      std::vector<std::string> out = List<std::string>(
          v, p, [&](const json& x, const std::string& q, std::vector<std::string>* o) {
            if (!x.is_string() || !ok(x.get<std::string>()))
              Fail(q, key == "arena"   ? "expected an arena: thread, global, system, mimalloc or jemalloc"
                      : key == "queue" ? "expected a queue: naive or optimized"
                                       : "expected a pinning policy: none, compact or scatter");
            o->push_back(x.get<std::string>());
          });
      (key == "arena" ? m->arena : key == "queue" ? m->queue : m->pin) = out;
    } else if (key == "scheduler") {
      m->scheduler = List<std::string>(
          v, p, [&](const json& x, const std::string& q, std::vector<std::string>* o) {
            if (!x.is_string() || !KnownScheduler(x.get<std::string>()))
              Fail(q, "unknown scheduler (known: " + Join(SchedulerNames()) + ")");
            o->push_back(x.get<std::string>());
          });
    } else if (key == "order_seed") {
      m->order_seed =
          List<int64_t>(v, p, [&](const json& x, const std::string& q, std::vector<int64_t>* o) {
            if (!x.is_number_integer() || x < 0) Fail(q, "expected an integer >= 0");
            o->push_back(x.get<int64_t>());
          });
    } else if (key == "extra_args") {
      if (!v.is_array()) Fail(p, "expected a list of strings");
      m->extra_args.clear();
      for (size_t i = 0; i < v.size(); ++i) {
        if (!v[i].is_string()) Fail(JsonPointerChild(p, i), "expected a string");
        m->extra_args.push_back(v[i].get<std::string>());
      }
    } else if (key == "repetitions") {
      if (!v.is_number_integer() || v < 1 || v > 1000)
        Fail(p, "expected a positive integer (at most 1000)");
      m->repetitions = v.get<int>();
    } else if (key == "time_limit_seconds") {
      m->time_limit_seconds = PositiveNumber(v, p);
    } else if (key == "cachegrind_time_limit_seconds") {
      m->cachegrind_time_limit_seconds = PositiveNumber(v, p);
    } else if (key == "cachegrind") {
      if (!v.is_boolean()) Fail(p, "expected true or false");
      m->cachegrind = v.get<bool>();
    }
  }

  JsonLocator locator_;
  std::string source_, base_dir_;
  int nproc_;
};

}  // namespace

bool KnownScheduler(const std::string& name) {
  const std::vector<std::string> names = SchedulerNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string HashHex(std::string_view bytes) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

SweepConfig ParseSweepConfig(std::string_view text, const std::string& source,
                             const std::string& base_dir, int nproc) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    const JsonLocator locator(text);
    const JsonLocator::Position p = locator.AtOffset(e.byte > 0 ? e.byte - 1 : 0);
    throw SweepConfigError(source + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) +
                           ": not valid JSON");
  } catch (const json::exception&) {  // a number past a double's range (out_of_range.406)
    const JsonLocator locator(text);
    const size_t at = locator.overflows().empty() ? 0 : locator.overflows()[0].begin;
    const JsonLocator::Position p = locator.AtOffset(at);
    throw SweepConfigError(source + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) +
                           ": a number too large for a double");
  }
  Parser parser(text, source, base_dir, nproc);
  return parser.Parse(root);
}

SweepConfig LoadSweepConfig(const std::string& path, int nproc) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SweepConfigError(path + ": cannot read the config file");
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const std::string base = fs::absolute(fs::path(path)).parent_path().string();
  return ParseSweepConfig(text, path, base, nproc);
}

}  // namespace hrad
