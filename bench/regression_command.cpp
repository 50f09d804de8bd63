// `hrad regress`: see regression_command.h.
#include "bench/regression_command.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bench/child_process.h"
#include "bench/output_file.h"
#include "bench/regression_compare.h"
#include "bench/regression_measure.h"
#include "bench/sweep_store.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class RegressUsage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One line of the history: what the plot draws per commit.
json HistoryLine(const json& m, const RegressArgs& args) {
  json cases = json::object();
  for (const auto& [name, c] : m["cases"].items()) {
    json line = json::object();
    if (c.contains("error")) {
      line["error"] = c["error"];
    } else {
      if (c.contains("counters"))
        for (const char* k :
             {"elements", "links", "transfers", "visibility_rays", "shooting_iterations"})
          if (c["counters"].contains(k)) line[k] = c["counters"][k];
      if (c.contains("instructions")) line["instructions"] = c["instructions"]["instructions"];
      for (const char* k : {"normalized_time", "speedup"})
        if (c.contains(k)) line[k] = c[k];
    }
    cases[name] = line;
  }
  return {{"commit", args.commit},
          {"commit_date", args.commit_date},
          {"subject", args.subject},
          {"measured", m["date"]},
          {"machine", m["machine"]["class"]},
          {"compiler", m["toolchain"]["compiler"]},
          {"calibration_seconds", m["calibration"]["median"]},
          {"cases", cases}};
}

std::string DefaultMicro(const std::string& hrad) {
  const fs::path p = fs::path(hrad).parent_path() / "hrad_micro";
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p.string() : "";
}

}  // namespace

CLI::App* AddRegressCommand(CLI::App& app, RegressArgs* a) {
  CLI::App* cmd = app.add_subcommand(
      "regress",
      "Regression check: work counters, instructions (cachegrind) and normalised time "
      "of a fixed set of solves against a baseline");
  cmd->add_option("cases", a->cases, "The regression set (bench/regression/cases.json)")
      ->required();
  cmd->add_option("--out", a->out, "Directory for regression.json, report.md, micro.json")
      ->required();
  cmd->add_option("--baseline", a->baseline,
                  "Baseline to compare with (results/baseline/regression.json)");
  cmd->add_option("--write-baseline", a->write_baseline,
                  "Write this measurement as the baseline here");
  cmd->add_option("--reason", a->reason, "Why the baseline is rewritten (recorded in it)");
  cmd->add_option("--history", a->history,
                  "Append one line for this commit to this JSON-lines file");
  cmd->add_option("--commit", a->commit,
                  "The commit measured (recorded in the baseline and history)");
  cmd->add_option("--commit-date", a->commit_date, "Its date (history)");
  cmd->add_option("--subject", a->subject, "Its subject line (history)");
  cmd->add_option("--only", a->only, "Only these cases (comma-separated)")->delimiter(',');
  cmd->add_flag("--no-instructions", a->no_instructions, "Skip every cachegrind run");
  cmd->add_flag("--no-micro", a->no_micro,
                "Leave out the micro kernels (an old commit's build has none)");
  cmd->add_option("--hrad", a->hrad,
                  "The hrad binary whose solves are measured (default: this one)");
  cmd->add_option("--micro", a->micro, "The hrad_micro binary (default: beside the measured hrad)");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  return cmd;
}

int RunRegressCommand(const RegressArgs& args) {
  try {
    if (args.baseline.empty() && args.write_baseline.empty() && args.history.empty())
      throw RegressUsage(
          "give --baseline FILE to compare with, --write-baseline FILE to write one, or --history "
          "FILE");
    if (!args.write_baseline.empty() && args.reason.empty())
      throw RegressUsage("--write-baseline needs --reason TEXT: why the baseline changes");
    if (!args.history.empty() && args.commit.empty())
      throw RegressUsage("--history needs --commit SHA");
    const RegressionCases cases = LoadRegressionCases(args.cases);
    for (const std::string& n : args.only)
      if (cases.Find(n) == nullptr)
        throw RegressUsage("--only: no case '" + n + "' in " + args.cases);
    std::vector<std::string> only = args.only;
    if (args.no_micro) {  // every case but the micro kernels (of those --only names)
      if (only.empty())
        for (const RegressionCase& c : cases.cases) only.push_back(c.name);
      std::erase_if(only,
                    [&](const std::string& n) { return cases.Find(n)->kind == CaseKind::kMicro; });
      if (only.empty()) throw RegressUsage("--no-micro leaves no case to measure");
    }
    json baseline;
    if (!args.baseline.empty()) {
      const std::optional<json> b = ReadJsonFile(args.baseline);
      if (!b || !b->is_object() || !b->contains("cases") || !(*b)["cases"].is_object())
        throw RegressUsage(args.baseline + ": not a regression baseline (no \"cases\" object)");
      baseline = *b;
    }
    fs::create_directories(args.out);
    RegressionSetup setup;
    setup.hrad = args.hrad.empty() ? SelfExecutable() : fs::absolute(args.hrad).string();
    if (!args.no_micro)
      setup.micro =
          args.micro.empty() ? DefaultMicro(setup.hrad) : fs::absolute(args.micro).string();
    setup.cachegrind = FindCachegrind();
    setup.instructions = !args.no_instructions;
    setup.work_dir = (fs::path(args.out) / "tmp").string();
    fs::create_directories(setup.work_dir);
    if (!args.no_micro) setup.micro_json = (fs::path(args.out) / "micro.json").string();
    setup.only = only;
    setup.quiet = args.quiet;
    json m = MeasureRegression(cases, setup);
    if (!args.commit.empty()) m["commit"] = args.commit;
    PendingOutputs outputs;
    outputs.Write(outputs.Reserve((fs::path(args.out) / "regression.json").string()),
                  m.dump(1) + "\n");
    fs::remove_all(setup.work_dir);

    int status = 0;
    if (!args.baseline.empty()) {
      json base = baseline;
      if (!only.empty())  // cases left out on purpose are not missing
        for (auto it = base["cases"].begin(); it != base["cases"].end();)
          it = m["cases"].contains(it.key()) ? std::next(it) : base["cases"].erase(it);
      const RegressionReport report = CompareRegression(base, m, cases.rules);
      const std::string md = RegressionMarkdown(report, baseline, m);
      outputs.Write(outputs.Reserve((fs::path(args.out) / "report.md").string()), md);
      std::fwrite(md.data(), 1, md.size(), stdout);
      std::fflush(stdout);
      if (report.Failures() > 0) {
        std::string names;
        for (const std::string& c : report.FailedCases()) names += (names.empty() ? "" : ", ") + c;
        std::fprintf(stderr, "regress: FAILED: %d signals in %s (%s/report.md)\n",
                     report.Failures(), names.c_str(), args.out.c_str());
        status = 3;
      } else if (!args.quiet) {
        std::fprintf(stderr, "regress: passed (%zu signals; %s/report.md)\n", report.rows.size(),
                     args.out.c_str());
      }
    }
    outputs.Commit();
    if (!args.write_baseline.empty()) {
      for (const auto& [name, c] : m["cases"].items())
        if (c.contains("error"))
          throw std::runtime_error("case '" + name + "' failed, so no baseline was written: " +
                                   c["error"].get<std::string>());
      json b = m;
      b["reason"] = args.reason;
      if (const fs::path dir = fs::path(args.write_baseline).parent_path(); !dir.empty())
        fs::create_directories(dir);
      PendingOutputs written;
      written.Write(written.Reserve(args.write_baseline), b.dump(1) + "\n");
      written.Commit();
      const fs::path micro = fs::path(args.out) / "micro.json";
      if (fs::exists(micro))
        fs::copy_file(micro, fs::path(args.write_baseline).parent_path() / "micro.json",
                      fs::copy_options::overwrite_existing);
      if (!args.quiet)
        std::fprintf(stderr, "regress: baseline written to %s\n", args.write_baseline.c_str());
    }
    if (!args.history.empty()) {
      const fs::path p(args.history);
      if (p.has_parent_path()) fs::create_directories(p.parent_path());
      std::ofstream out(args.history, std::ios::app);
      out << HistoryLine(m, args).dump() << "\n";
      if (!out) throw std::runtime_error("cannot append to " + args.history);
    }
    return status;
  } catch (const RegressionCasesError& e) {
    std::fprintf(stderr, "hrad: error: %s\n", e.what());
    return 2;
  } catch (const RegressUsage& e) {
    std::fprintf(stderr, "hrad: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace hrad
