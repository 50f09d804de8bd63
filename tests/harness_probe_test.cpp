// The harness's hardware probes degrade, never abort: PAPI reports `available: false` with
// its reason where the machine has no counters, and real hit rates where it has; pinning
// binds workers where hwloc can.
#include "bench/harness_probe.h"

#include <gtest/gtest.h>

#include <thread>

#include "bench/papi_counters.h"
#include "bench/topology.h"

namespace hrad {
namespace {

TEST(PapiJson, UnavailableCarriesTheReason) {
  const nlohmann::json j = PapiJson({}, "perf_event component disabled: no PMU");
  EXPECT_FALSE(j["available"].get<bool>());
  EXPECT_EQ(j["reason"], "perf_event component disabled: no PMU");
}

TEST(PapiJson, AvailableGivesPerThreadAndTotalHitRates) {
  PapiValues a, b;
  a.counts = {1000, 100, 100, 50};  // L1 90 %, L2 50 %
  b.counts = {3000, 100, 100, 10};  // L1 96.7 %, L2 90 %
  const nlohmann::json j = PapiJson({a, b}, "");
  ASSERT_TRUE(j["available"].get<bool>());
  ASSERT_EQ(j["threads"].size(), 2u);
  EXPECT_NEAR(j["threads"][0]["l1_hit_rate"].get<double>(), 0.9, 1e-12);
  EXPECT_NEAR(j["threads"][1]["l2_hit_rate"].get<double>(), 0.9, 1e-12);
  EXPECT_NEAR(j["l1_hit_rate"].get<double>(), 1 - 200.0 / 4000, 1e-12);
  EXPECT_NEAR(j["l2_hit_rate"].get<double>(), 1 - 60.0 / 200, 1e-12);
  PapiValues partial;
  partial.counts = {-1, 5, 100, 10};  // an event the CPU could not count
  const nlohmann::json k = PapiJson({partial}, "");
  EXPECT_TRUE(k["l1_hit_rate"].is_null());
  EXPECT_NEAR(k["l2_hit_rate"].get<double>(), 0.9, 1e-12);
}

// On this machine either way: counters work (then they count something) or they say why
// not; starting and stopping never fails the run.
TEST(PapiThreadCounters, DegradeCleanlyOnThisMachine) {
  PapiThreadCounters counters;
  counters.Start();
  volatile double sink = 0;
  for (int i = 0; i < 100000; ++i) sink = sink + i * 0.5;
  const PapiValues v = counters.Stop();
  if (counters.ok()) {
    bool counted = false;
    for (long long c : v.counts) counted |= c > 0;
    EXPECT_TRUE(counted);
    EXPECT_TRUE(counters.error().empty());
  } else {
    EXPECT_FALSE(counters.error().empty());
    for (long long c : v.counts) EXPECT_EQ(c, -1);
    const nlohmann::json j = PapiJson({}, counters.error());
    EXPECT_FALSE(j["available"].get<bool>());
  }
}

TEST(Topology, DescribesTheMachine) {
  const nlohmann::json t = TopologyJson();
  ASSERT_TRUE(t.contains("cores"));
  EXPECT_GE(t["cores"].get<int>(), 1);
  EXPECT_GE(t["pus"].get<int>(), t["cores"].get<int>());
}

TEST(HarnessProbe, PinsWorkersWhenAsked) {
  for (PinPolicy pin : {PinPolicy::kNone, PinPolicy::kCompact, PinPolicy::kScatter}) {
    HarnessProbe probe(2, pin, nullptr);
    std::thread worker([&] {  // a thread of its own: binding it leaves the test's alone
      probe.OnWorkerStart(1);
      probe.OnWorkerStop(1);
    });
    worker.join();
    if (pin == PinPolicy::kNone) EXPECT_EQ(probe.pinned()[1], -1);
    else EXPECT_GE(probe.pinned()[1], 0) << PinName(pin);
  }
  PinPolicy p;
  EXPECT_TRUE(ParsePin("scatter", &p));
  EXPECT_FALSE(ParsePin("everywhere", &p));
}

}  // namespace
}  // namespace hrad
