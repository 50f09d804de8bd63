// Files the loader tests write, and what loading them warned of: each test gets a folder of its own under the test temp
// directory, so tests may run in parallel.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenes/scene.h"

namespace hrad::testing {

// <temp>/<suite>/<this test's name>, created.
inline std::string TestDir(const std::string& suite) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / suite / info->name();
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Writes `text` to `name` (which may hold folders) in TestDir(suite); returns its path.
inline std::string WriteTestFile(const std::string& suite, const std::string& name,
                                 const std::string& text) {
  const std::filesystem::path path = std::filesystem::path(TestDir(suite)) / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// How many of the scene's load warnings are of `kind`.
inline size_t CountWarnings(const Scene& scene, const std::string& kind) {
  size_t n = 0;
  for (const SceneWarning& w : scene.warnings) n += w.kind == kind;
  return n;
}

}  // namespace hrad::testing
