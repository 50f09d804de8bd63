// Regression cases file parsing and validation.
//
// Top level: "description", "repetitions", "time_limit_seconds", "rules" (any of
// RegressionRules' fields by name) and "cases", a list of objects with "name", "what" and
// either "scene" (+ "args", "variant", "threads", "against", "cachegrind", "order_seeds") or
// "micro".
#include "bench/regression_cases.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "scenes/builtin.h"
#include "scenes/json_locator.h"
#include "variants/registry.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::set<std::string> kTopKeys = {"description", "repetitions", "time_limit_seconds", "rules",
                                        "cases"};
const std::set<std::string> kCaseKeys = {"name",    "what",    "scene",      "args",
                                         "variant", "threads", "against",    "micro",
                                         "cachegrind", "order_seeds"};

std::string Join(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

class Parser {
 public:
  Parser(std::string_view text, std::string source, std::string base_dir)
      : locator_(text), source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void Fail(const std::string& pointer, const std::string& message) const {
    const JsonLocator::Position p = locator_.ValueAt(pointer);
    std::string where = source_;
    if (p.line > 0) where += ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
    throw RegressionCasesError(where + ": " + (pointer.empty() ? "/" : pointer) + ": " + message);
  }

  RegressionCases Parse(const json& root) {
    if (!locator_.duplicates().empty()) {
      const JsonLocator::Duplicate& d = locator_.duplicates().front();
      Fail(JsonPointerChild(d.object, d.key), "key given twice");
    }
    if (!root.is_object()) Fail("", "expected an object");
    RegressionCases out;
    out.source = source_;
    for (const auto& [key, value] : root.items())
      if (!kTopKeys.count(key))
        Fail(JsonPointerChild("", key), "unknown key (keys: " + Join(kTopKeys) + ")");
    if (root.contains("description")) out.description = String(root["description"], "/description");
    if (root.contains("repetitions"))
      out.repetitions = Integer(root["repetitions"], "/repetitions", 1, 100);
    if (root.contains("time_limit_seconds"))
      out.time_limit_seconds = Positive(root["time_limit_seconds"], "/time_limit_seconds");
    if (root.contains("rules")) ParseRules(root["rules"], &out.rules);
    if (!root.contains("cases")) Fail("", "no \"cases\"");
    const json& cases = root["cases"];
    if (!cases.is_array() || cases.empty()) Fail("/cases", "expected a non-empty list of cases");
    for (size_t i = 0; i < cases.size(); ++i)
      out.cases.push_back(ParseCase(cases[i], JsonPointerChild("/cases", i), out));
    return out;
  }

 private:
  std::string String(const json& v, const std::string& p) const {
    if (!v.is_string() || v.get<std::string>().empty()) Fail(p, "expected a non-empty string");
    return v.get<std::string>();
  }
  int Integer(const json& v, const std::string& p, int lo, int hi) const {
    if (!v.is_number_integer() || v.get<int64_t>() < lo || v.get<int64_t>() > hi)
      Fail(p, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v.get<int>();
  }
  double Positive(const json& v, const std::string& p) const {
    if (!v.is_number() || !(v.get<double>() > 0)) Fail(p, "expected a positive number");
    return v.get<double>();
  }

  void ParseRules(const json& rules, RegressionRules* r) const {
    if (!rules.is_object()) Fail("/rules", "expected an object");
    const std::map<std::string, double*> fields = {
        {"energy_relative", &r->energy_relative},
        {"instruction_threshold", &r->instruction_threshold},
        {"miss_threshold", &r->miss_threshold},
        {"time_ratio", &r->time_ratio},
        {"parallel_energy", &r->parallel_energy},
        {"parallel_answer", &r->parallel_answer},
        {"parallel_elements", &r->parallel_elements}};
    for (const auto& [key, value] : rules.items()) {
      const std::string p = JsonPointerChild("/rules", key);
      auto it = fields.find(key);
      if (it == fields.end()) {
        std::set<std::string> names;
        for (const auto& f : fields) names.insert(f.first);
        Fail(p, "unknown rule (rules: " + Join(names) + ")");
      }
      *it->second = Positive(value, p);
    }
    if (r->time_ratio <= 1) Fail("/rules/time_ratio", "expected a ratio above 1");
  }

  RegressionCase ParseCase(const json& c, const std::string& p,
                           const RegressionCases& so_far) const {
    if (!c.is_object()) Fail(p, "expected an object");
    for (const auto& [key, value] : c.items())
      if (!kCaseKeys.count(key))
        Fail(JsonPointerChild(p, key), "unknown key (case keys: " + Join(kCaseKeys) + ")");
    RegressionCase rc;
    if (!c.contains("name")) Fail(p, "no \"name\"");
    rc.name = String(c["name"], JsonPointerChild(p, "name"));
    if (rc.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_.") != std::string::npos)
      Fail(JsonPointerChild(p, "name"), "names use a-z, 0-9, '-', '_' and '.' only");
    if (so_far.Find(rc.name) != nullptr) Fail(JsonPointerChild(p, "name"), "name given twice");
    if (c.contains("what")) rc.what = String(c["what"], JsonPointerChild(p, "what"));
    const bool micro = c.contains("micro"), scene = c.contains("scene");
    if (micro == scene)
      Fail(p, "expected exactly one of \"scene\" (a solve) and \"micro\" (a kernel)");
    if (micro) {
      for (const char* k : {"args", "variant", "threads", "against", "cachegrind", "order_seeds"})
        if (c.contains(k)) Fail(JsonPointerChild(p, k), "not a key of a micro case");
      rc.kind = CaseKind::kMicro;
      rc.micro = String(c["micro"], JsonPointerChild(p, "micro"));
      return rc;
    }
    ParseScene(c["scene"], JsonPointerChild(p, "scene"), &rc);
    if (c.contains("args")) {
      const json& a = c["args"];
      if (!a.is_array()) Fail(JsonPointerChild(p, "args"), "expected a list of strings");
      for (size_t i = 0; i < a.size(); ++i) {
        const std::string q = JsonPointerChild(JsonPointerChild(p, "args"), i);
        rc.solve_args.push_back(String(a[i], q));
        for (const char* banned :
             {"--variant", "--threads", "--json", "--ply", "--png", "-q", "--quiet"})
          if (rc.solve_args.back() == banned)
            Fail(q, std::string("the check sets ") + banned +
                        " itself (use \"variant\" and \"threads\")");
      }
    }
    if (c.contains("variant")) {
      rc.variant = String(c["variant"], JsonPointerChild(p, "variant"));
      const std::vector<std::string> names = VariantRegistry::Names();
      if (std::find(names.begin(), names.end(), rc.variant) == names.end())
        Fail(JsonPointerChild(p, "variant"), "unknown variant '" + rc.variant + "'");
    }
    if (c.contains("threads"))
      rc.threads = Integer(c["threads"], JsonPointerChild(p, "threads"), 1, 1024);
    if (c.contains("cachegrind")) {
      if (!c["cachegrind"].is_boolean())
        Fail(JsonPointerChild(p, "cachegrind"), "expected true or false");
      rc.cachegrind = c["cachegrind"].get<bool>();
    }
    const bool parallel = rc.variant != "sequential";
    if (c.contains("order_seeds")) {
      const std::string q = JsonPointerChild(p, "order_seeds");
      if (parallel) Fail(q, "only a sequential case has order seeds");
      const json& a = c["order_seeds"];
      if (!a.is_array()) Fail(q, "expected a list of integers");
      for (size_t i = 0; i < a.size(); ++i)
        rc.order_seeds.push_back(Integer(a[i], JsonPointerChild(q, i), 1, 1 << 30));
      for (const std::string& arg : rc.solve_args)
        if (arg == "--order-seed") Fail(q, "the case's args already set --order-seed");
    }
    if (!parallel) {
      if (c.contains("against"))
        Fail(JsonPointerChild(p, "against"), "only parallel cases have a sequential case");
      if (rc.threads != 1)
        Fail(JsonPointerChild(p, "threads"), "a sequential case runs on 1 thread");
      return rc;
    }
    rc.kind = CaseKind::kParallel;
    rc.cachegrind = false;
    if (!c.contains("against")) Fail(p, "a parallel case needs \"against\": its sequential case");
    rc.against = String(c["against"], JsonPointerChild(p, "against"));
    const RegressionCase* seq = so_far.Find(rc.against);
    if (seq == nullptr || seq->kind != CaseKind::kSequential)
      Fail(JsonPointerChild(p, "against"),
           "no sequential case '" + rc.against + "' before this one");
    if (seq->scene_arg != rc.scene_arg || seq->solve_args != rc.solve_args)
      Fail(JsonPointerChild(p, "against"),
           "'" + rc.against + "' solves another scene or with other args");
    return rc;
  }

  void ParseScene(const json& v, const std::string& q, RegressionCase* rc) const {
    const std::string spec = String(v, q);
    rc->scene = spec;
    if (FindBuiltinScene(spec.substr(0, spec.find(':'))) != nullptr) {
      rc->scene_arg = spec;  // parameters are checked by the solve itself
      return;
    }
    fs::path file(spec);
    if (file.is_relative()) file = fs::path(base_dir_) / file;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      Fail(q, "unknown scene '" + spec +
                  "': not a built-in nor a file (relative paths are from "
                  "the cases file's folder)");
    rc->scene_arg = fs::absolute(file).lexically_normal().string();
  }

  JsonLocator locator_;
  std::string source_, base_dir_;
};

}  // namespace

const RegressionCase* RegressionCases::Find(std::string_view name) const {
  for (const RegressionCase& c : cases)
    if (c.name == name) return &c;
  return nullptr;
}

RegressionCases ParseRegressionCases(std::string_view text, const std::string& source,
                                     const std::string& base_dir) {
  Parser parser(text, source, base_dir);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    const JsonLocator::Position p = JsonLocator(text).AtOffset(e.byte > 0 ? e.byte - 1 : 0);
    throw RegressionCasesError(source + ":" + std::to_string(p.line) + ":" +
                               std::to_string(p.column) + ": not valid JSON");
  } catch (const json::exception&) {  // a number past a double's range (out_of_range.406)
    const JsonLocator locator(text);
    const size_t at = locator.overflows().empty() ? 0 : locator.overflows()[0].begin;
    const JsonLocator::Position p = locator.AtOffset(at);
    throw RegressionCasesError(source + ":" + std::to_string(p.line) + ":" +
                               std::to_string(p.column) + ": a number too large for a double");
  }
  return parser.Parse(root);
}

RegressionCases LoadRegressionCases(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RegressionCasesError(path + ": cannot read the cases file");
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  return ParseRegressionCases(text, path, fs::absolute(fs::path(path)).parent_path().string());
}

}  // namespace hrad
