// The regression check's comparison rules: see regression_compare.h.
#include "bench/regression_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace hrad {
namespace {

using nlohmann::json;

// 1234567 -> "1,234,567"; other numbers with 4 significant digits.
std::string Number(const json& v) {
  if (v.is_null()) return "—";
  if (v.is_number_integer() || (v.is_number() && std::fabs(v.get<double>()) >= 1e4 &&
                                v.get<double>() == std::floor(v.get<double>()))) {
    const long long n =
        v.is_number_integer() ? v.get<long long>() : static_cast<long long>(v.get<double>());
    std::string digits = std::to_string(n < 0 ? -n : n), out;
    for (size_t i = 0; i < digits.size(); ++i) {
      if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
      out += digits[i];
    }
    return (n < 0 ? "-" : "") + out;
  }
  if (v.is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    return buf;
  }
  if (v.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", v[i].get<double>());
      out += (i ? ", " : "") + std::string(buf);
    }
    return out + "]";
  }
  return v.dump();
}

std::string Percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f %%", 100 * share);
  return buf;
}

std::string Ratio(double r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "×%.2f", r);
  return buf;
}

double Total(const json& rgb) {
  double s = 0;
  if (rgb.is_array())
    for (const json& v : rgb) s += std::fabs(v.get<double>());
  return s;
}

bool EnergyKey(const std::string& key) { return key.rfind("energy_", 0) == 0; }

// Equal under the counters' rule: integers exactly, energies to `tolerance` W.
bool SameCounter(const std::string& key, const json& a, const json& b, double tolerance) {
  if (!EnergyKey(key)) return a == b;
  if (!a.is_array() || !b.is_array() || a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!(std::fabs(a[i].get<double>() - b[i].get<double>()) <= tolerance)) return false;
  return true;
}

class Comparer {
 public:
  Comparer(const json& baseline, const json& now, const RegressionRules& rules)
      : base_(baseline), now_(now), rules_(rules) {}

  RegressionReport Run() {
    report_.same_machine = base_.value("machine", json::object()).value("class", std::string()) ==
                           now_.value("machine", json::object()).value("class", std::string("?"));
    report_.same_toolchain = base_.value("toolchain", json()) == now_.value("toolchain", json("?"));
    if (!report_.same_machine)
      report_.notes.push_back(
          "baseline from another machine class (" +
          base_.value("machine", json::object()).value("class", std::string("unknown")) +
          "): counters compared, instructions and times only reported");
    else if (!report_.same_toolchain)
      report_.notes.push_back("baseline from another toolchain (" +
                              base_.value("toolchain", json()).dump() +
                              "): counters and times compared, instructions only reported");
    const json& base_cases = BaseCases();
    for (const auto& [name, c] : now_.at("cases").items()) {
      const json* b = base_cases.contains(name) ? &base_cases[name] : nullptr;
      Case(name, c, b);
    }
    for (const auto& [name, c] : base_cases.items())
      if (!now_.at("cases").contains(name))
        Row(name, "run", "measured", "not measured", "", Verdict::kFail,
            "in the baseline, not in the cases file (rewrite the baseline if it was removed)");
    return report_;
  }

 private:
  const json& BaseCases() const {
    static const json kEmpty = json::object();
    return base_.contains("cases") ? base_["cases"] : kEmpty;
  }

  void Row(const std::string& c, const std::string& signal, std::string b, std::string n,
           std::string change, Verdict v, std::string note = "") {
    report_.rows.push_back(
        {c, signal, std::move(b), std::move(n), std::move(change), v, std::move(note)});
  }

  void Case(const std::string& name, const json& c, const json* b) {
    if (c.contains("error")) {
      Row(name, "run", b ? "ran" : "—", "failed", "", Verdict::kFail,
          c["error"].get<std::string>());
      return;
    }
    if (b != nullptr && b->contains("error"))
      b = nullptr;  // a baseline that failed compares as new
    const std::string kind = c.value("kind", std::string());
    if (kind == "sequential") {
      Counters(name, c, b);
      if (!c.value("nondeterministic", json::array()).empty())
        Row(name, "determinism", "", c["nondeterministic"].dump(), "", Verdict::kFail,
            "counters differ between repetitions of the same sequential solve");
    }
    if (kind == "parallel") Invariants(name, c, b);
    if (kind != "parallel") Instructions(name, c, b);
    if (kind != "micro")
      Time(name, c, b, "normalized_time", "normalised time", /*higher_is_worse=*/true);
    if (kind == "parallel") Time(name, c, b, "speedup", "speed-up", /*higher_is_worse=*/false);
  }

  void Counters(const std::string& name, const json& c, const json* b) {
    const json& now = c.at("counters");
    if (b == nullptr) {
      Row(name, "counters", "—", std::to_string(now.size()) + " counters", "", Verdict::kNew,
          "new case: not in the baseline");
      return;
    }
    const json& base = b->at("counters");
    const double tolerance =
        rules_.energy_relative * std::max(Total(base.value("energy_emitted", json())), 1e-300);
    std::set<std::string> keys;
    for (const auto& [k, v] : now.items()) keys.insert(k);
    for (const auto& [k, v] : base.items()) keys.insert(k);
    int differ = 0;
    for (const std::string& k : keys) {
      const json bv = base.value(k, json()), nv = now.value(k, json());
      if (SameCounter(k, bv, nv, tolerance)) continue;
      ++differ;
      std::string change;
      if (bv.is_number() && nv.is_number() && bv.get<double>() != 0)
        change = Percent(nv.get<double>() / bv.get<double>() - 1);
      Row(name, k, Number(bv), Number(nv), change, Verdict::kFail,
          EnergyKey(k) ? "energy differs beyond the counters' tolerance" : "work counter changed");
    }
    if (differ == 0)
      Row(name, "counters", std::to_string(base.size()) + " counters", "all equal", "0",
          Verdict::kOk);
  }

  void Instructions(const std::string& name, const json& c, const json* b) {
    if (!c.contains("instructions")) {
      if (c.contains("instructions_skipped"))
        Row(name, "instructions", "", "skipped", "", Verdict::kReported,
            c["instructions_skipped"].get<std::string>());
      return;
    }
    const bool comparable = report_.same_machine && report_.same_toolchain;
    const std::pair<const char*, double> signals[] = {
        {"instructions", rules_.instruction_threshold},
        {"d1_misses", rules_.miss_threshold},
        {"ll_data_misses", rules_.miss_threshold}};
    for (const auto& [key, threshold] : signals) {
      const double n = c["instructions"].value(key, 0.0);
      const json* bi =
          b != nullptr && b->contains("instructions") ? &(*b)["instructions"] : nullptr;
      const std::string signal =
          std::string(key) == "instructions" ? "instructions" : std::string(key) + " (simulated)";
      if (bi == nullptr) {
        Row(name, signal, "—", Number(n), "", Verdict::kNew, "not in the baseline");
        continue;
      }
      const double base = bi->value(key, 0.0);
      const double change = base > 0 ? n / base - 1 : (n > 0 ? INFINITY : 0.0);
      Verdict v = Verdict::kReported;
      std::string note = comparable ? "" : "other machine class or toolchain";
      if (comparable) {
        v = change > threshold ? Verdict::kFail : Verdict::kOk;
        if (v == Verdict::kFail)
          note = "above the " + Percent(threshold).substr(1) + " threshold";
        else if (change < -threshold)
          note = "fewer than the baseline: rewrite it to keep the gain";
      }
      Row(name, signal, Number(base), Number(n), Percent(change), v, note);
    }
  }

  void Time(const std::string& name, const json& c, const json* b, const char* key,
            const char* signal, bool higher_is_worse) {
    if (!c.contains(key)) return;
    const double n = c[key].get<double>();
    if (b == nullptr || !b->contains(key)) {
      Row(name, signal, "—", Number(n), "", Verdict::kNew, "not in the baseline");
      return;
    }
    const double base = (*b)[key].get<double>();
    const double worse = higher_is_worse ? n / std::max(base, 1e-300) : base / std::max(n, 1e-300);
    Verdict v = Verdict::kReported;
    std::string note = "advisory: other machine class";
    if (report_.same_machine) {
      v = worse > rules_.time_ratio ? Verdict::kFail : Verdict::kOk;
      note = v == Verdict::kFail
                 ? "worse than the " + Ratio(rules_.time_ratio).substr(2) + "x ratio"
                 : "";
    }
    Row(name, signal, Number(base), Number(n), Ratio(n / std::max(base, 1e-300)), v, note);
  }

  void Invariants(const std::string& name, const json& c, const json* b) {
    const json& inv = c.at("invariants");
    const std::string against = c.value("against", std::string());
    // The sequential case's order seeds, when it has them, widen the element check.
    std::string seeds;
    if (const auto it = now_.find("cases"); it != now_.end() && it->contains(against))
      if (const auto o = (*it)[against].find("order_seed_elements");
          o != (*it)[against].end() && o->contains("seeds"))
        for (const json& seed : (*o)["seeds"])
          seeds += (seeds.empty() ? "" : ", ") + std::to_string(seed.get<int>());
    const std::tuple<const char*, const char*, double> checks[] = {
        {"energy_created", "energy created vs sequential", rules_.parallel_energy},
        {"answer_deviation", "answer vs sequential", rules_.parallel_answer},
        {"elements_share", "elements vs sequential", rules_.parallel_elements}};
    for (const auto& [key, signal, limit] : checks) {
      const double v = inv.value(key, INFINITY);
      const bool elements = std::string_view(key) == "elements_share";
      Row(name, signal, "≤ " + Number(limit), Number(v), "",
          v <= limit ? Verdict::kOk : Verdict::kFail,
          "against " + against + (elements && !seeds.empty() ? " and its order seeds " + seeds : "") +
              " in this run, worst of the repetitions");
    }
    if (b == nullptr || !b->contains("counters")) return;
    for (const char* k : {"elements", "transfers", "shooting_iterations"}) {
      const json bv = (*b)["counters"].value(k, json()), nv = c["counters"].value(k, json());
      if (bv.is_null() || nv.is_null()) continue;
      Row(name, k, Number(bv), Number(nv),
          bv.get<double>() != 0 ? Percent(nv.get<double>() / bv.get<double>() - 1) : "",
          Verdict::kReported, "parallel runs are not deterministic: reported, not compared");
    }
  }

  const json& base_;
  const json& now_;
  const RegressionRules& rules_;
  RegressionReport report_;
};

std::string Cell(std::string s) {
  for (size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  for (char& ch : s)
    if (ch == '\n') ch = ' ';
  return s;
}

}  // namespace

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kFail:
      return "FAIL";
    case Verdict::kReported:
      return "reported";
    case Verdict::kNew:
      return "new";
  }
  return "?";
}

int RegressionReport::Failures() const {
  return static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const RegressionRow& r) {
    return r.verdict == Verdict::kFail;
  }));
}

std::vector<std::string> RegressionReport::FailedCases() const {
  std::vector<std::string> out;
  for (const RegressionRow& r : rows)
    if (r.verdict == Verdict::kFail && std::find(out.begin(), out.end(), r.case_name) == out.end())
      out.push_back(r.case_name);
  return out;
}

RegressionReport CompareRegression(const json& baseline, const json& now,
                                   const RegressionRules& rules) {
  return Comparer(baseline, now, rules).Run();
}

std::string RegressionMarkdown(const RegressionReport& report, const json& baseline,
                               const json& now) {
  auto machine = [](const json& j) {
    return j.value("machine", json::object()).value("class", std::string("unknown"));
  };
  std::string md = "## hrad regression check\n\n";
  md += "- now: " + now.value("date", std::string("?")) + ", " + machine(now) + ", " +
        now.value("toolchain", json::object()).value("compiler", std::string("?")) + "\n";
  md += "- baseline: " + baseline.value("date", std::string("?")) + ", " + machine(baseline) +
        (baseline.contains("commit") ? ", commit " + baseline["commit"].get<std::string>() : "") +
        (baseline.contains("reason") ? ", written because: " + baseline["reason"].get<std::string>()
                                     : "") +
        "\n";
  char cal[128];
  std::snprintf(cal, sizeof cal,
                "- calibration kernel: %.4f s now, %.4f s in the baseline (median)\n",
                now.value("calibration", json::object()).value("median", 0.0),
                baseline.value("calibration", json::object()).value("median", 0.0));
  md += cal;
  for (const std::string& n : report.notes) md += "- " + n + "\n";
  md += "\n| case | signal | baseline | now | change | verdict |\n|---|---|---|---|---|---|\n";
  for (const RegressionRow& r : report.rows) {
    std::string verdict = VerdictName(r.verdict);
    if (r.verdict == Verdict::kFail) verdict = "**FAIL**";
    if (!r.note.empty()) verdict += ": " + r.note;
    md += "| " + Cell(r.case_name) + " | " + Cell(r.signal) + " | " + Cell(r.baseline) + " | " +
          Cell(r.now) + " | " + Cell(r.change) + " | " + Cell(verdict) + " |\n";
  }
  const int failures = report.Failures();
  md += "\n";
  if (failures == 0) {
    md += "**passed**: " + std::to_string(report.rows.size()) + " signals, none failed.\n";
  } else {
    std::string cases;
    for (const std::string& c : report.FailedCases()) cases += (cases.empty() ? "" : ", ") + c;
    md += "**failed**: " + std::to_string(failures) + " of " + std::to_string(report.rows.size()) +
          " signals, in " + cases + ".\n";
  }
  return md;
}

}  // namespace hrad
