// Runs the built `hrad` binary (HRAD_BINARY, set by tests/CMakeLists.txt) with arguments, for
// the end-to-end tests: exit status and everything it printed; and reads the JSON it wrote.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace hrad::testing {

struct CommandRun {
  int status;          // exit status, -1 if it did not exit normally
  std::string output;  // stdout and stderr
};

// `env`: assignments put before the command ("NAME=value ...").
inline CommandRun Hrad(const std::string& args, const std::string& env = "") {
  const std::string cmd = (env.empty() ? "" : env + " ") + std::string(HRAD_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A JSON file the command wrote (throws nlohmann's parse_error on a cut or empty one).
inline nlohmann::json ReadJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace hrad::testing
