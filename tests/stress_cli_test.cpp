// `hrad stress` end to end: a few real random parallel solves pass; a solve that crashes,
// hangs or gains energy is caught, named, and printed with the command that reproduces it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/hrad_command.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::Hrad;

fs::path Dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "hrad_stress_cli_test" / info->name();
  fs::create_directories(dir);
  return dir;
}

// A stand-in for hrad: a shell script that runs `body` for every parallel solve and passes
// sequential ones (no --variant) to the real hrad.
std::string FakeHrad(const std::string& body) {
  const fs::path path = Dir() / "fake-hrad";
  std::ofstream(path) << "#!/bin/sh\ncase \" $* \" in *' --variant '*) " << body
                      << " ;; *) exec " << HRAD_BINARY << " \"$@\" ;; esac\n";
  fs::permissions(path, fs::perms::owner_all);
  return path.string();
}

TEST(StressCommand, RandomParallelSolvesPass) {
  const std::string json = (Dir() / "stress.json").string();
  const auto r = Hrad("stress 6 --seed 3 --json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("6 runs (seed 3)"));
  const auto j = nlohmann::json::parse(std::ifstream(json));
  EXPECT_EQ(j["passed"], 6);
  EXPECT_EQ(j["failures"].size(), 0u);
}

TEST(StressCommand, ACrashIsNamedWithItsCommand) {
  const auto r = Hrad("stress 2 --hrad " + FakeHrad("kill -SEGV $$"));
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("run 0 FAILED (crash): killed by signal 11"));
  EXPECT_THAT(r.output, HasSubstr("reproduce: "));
  EXPECT_THAT(r.output, HasSubstr("--variant"));
  EXPECT_THAT(r.output, HasSubstr("2 crashes"));
}

TEST(StressCommand, AHangIsCaughtByTheWatchdog) {
  const auto r = Hrad("stress 1 --timeout 1 --hrad " + FakeHrad("sleep 30"));
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("FAILED (hang): no result after 1 s"));
}

// The parallel "solve" writes a result whose absorbed light exceeds what was emitted: more
// than 1e-4 is a failure whatever the sequential solve does (no reordering excuses it);
// within 1e-4 it is not an energy gain.
TEST(StressCommand, AnyEnergyCreatedFails) {
  const auto fake = [](const char* absorbed) {
    return FakeHrad(std::string("for a; do [ \"$prev\" = --json ] && out=\"$a\"; prev=\"$a\"; done; "
                                "printf '{\"stats\": {\"convergence\": 1, \"elements\": 1}, "
                                "\"energy\": {\"emitted\": [1, 1, 1], \"absorbed\": [") +
                    absorbed + ", 1, 1], \"unshot\": [0, 0, 0]}, \"surfaces\": []}' > \"$out\"");
  };
  const auto r = Hrad("stress 1 --hrad " + fake("1.5"));
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("FAILED (energy_gained): created 50 % of the emitted energy"));
  EXPECT_THAT(r.output, Not(HasSubstr("order-dependent, not a failure")));
  const auto slight = Hrad("stress 1 --hrad " + fake("1.0002"));
  EXPECT_EQ(slight.status, 3) << slight.output;
  EXPECT_THAT(slight.output, HasSubstr("FAILED (energy_gained)"));
  // (It may still disagree with the real sequential solve: the fake has no surfaces.)
  const auto within = Hrad("stress 1 --hrad " + fake("1.00005"));
  EXPECT_THAT(within.output, Not(HasSubstr("energy_gained"))) << within.output;
  EXPECT_THAT(within.output, HasSubstr("0 energy gains")) << within.output;
}

TEST(StressCommand, BadUsage) {
  EXPECT_EQ(Hrad("stress 0").status, 2);
  EXPECT_EQ(Hrad("stress").status, 2);
}

}  // namespace
}  // namespace hrad
