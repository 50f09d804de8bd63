// One child process with a time limit: its own process group (killed whole on timeout or
// interrupt), dies with its parent, stdout to /dev/null, the tail of stderr kept.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace hrad {

struct ChildResult {
  bool started = false;      // false: fork or exec failed (`error` says why)
  int exit_code = -1;        // when it exited
  int signal = 0;            // when a signal ended it
  bool timed_out = false;    // killed at the time limit
  bool interrupted = false;  // killed because `stop` was set
  double wall_seconds = 0;
  double cpu_seconds = 0;   // user + system of the child and its threads
  std::string stderr_tail;  // the last few KB
  std::string error;

  bool ok() const { return started && exit_code == 0 && !timed_out && !interrupted; }
  // "exit status 2", "killed by signal 11 (Segmentation fault)", "timeout after 2 s", …
  std::string Reason() const;
};

// Runs argv[0] (a path) with argv. `stop`, when set by a signal handler, kills the child;
// `tick` is called every few tens of milliseconds while it runs.
ChildResult RunChild(const std::vector<std::string>& argv, double time_limit_seconds,
                     const std::atomic<bool>* stop = nullptr,
                     const std::function<void()>& tick = {}, size_t tail_bytes = 4096);

// This executable's absolute path (/proc/self/exe resolved).
std::string SelfExecutable();

// argv as a POSIX shell takes it back: a word with anything but letters, digits and
// _@%+=:,./- in single quotes.
std::string QuotedCommand(const std::vector<std::string>& argv);

// Now, in UTC: "2026-12-22T01:30:00Z" (what runs and measurements record as their date).
std::string UtcTimestamp();

}  // namespace hrad
