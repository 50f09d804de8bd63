// Every fuzz seed and every input a fuzzer ever crashed on (tests/fuzz/{seeds,crashes}/
// TARGET/), replayed through its target's body: each must end in the reader's own error
// or load, never crash, hang or throw anything else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/fuzz/fuzz_entries.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;

TEST(FuzzInputs, EverySeedAndCrashReplaysCleanly) {
  int replayed = 0;
  for (const fuzz::Target& target : fuzz::Targets()) {
    for (const char* kind : {"seeds", "crashes"}) {
      const fs::path dir = fs::path(HRAD_SOURCE_DIR) / "tests" / "fuzz" / kind / target.name;
      if (!fs::is_directory(dir)) continue;
      for (const auto& entry : fs::directory_iterator(dir)) {
        std::ifstream in(entry.path(), std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        SCOPED_TRACE(entry.path().string());
        EXPECT_NO_THROW(target.run(text.str()));
        ++replayed;
      }
    }
  }
  // The seeds are committed: a missing folder is a broken checkout, not a pass.
  EXPECT_GT(replayed, 20);
}

}  // namespace
}  // namespace hrad
