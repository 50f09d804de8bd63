// fork + exec with a time limit.
#include "bench/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>

namespace hrad {
namespace {

double Seconds(const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; }

}  // namespace

std::string ChildResult::Reason() const {
  if (!started) return "could not start: " + error;
  if (interrupted) return "interrupted";
  if (timed_out) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "timeout after %.0f s", wall_seconds);
    return buf;
  }
  if (signal != 0)
    return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exit status " + std::to_string(exit_code);
}

std::string SelfExecutable() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

ChildResult RunChild(const std::vector<std::string>& argv, double time_limit_seconds,
                     const std::atomic<bool>* stop, const std::function<void()>& tick,
                     size_t tail_bytes) {
  ChildResult r;
  int err_pipe[2];
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    r.error = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    r.error = std::string("fork: ") + std::strerror(errno);
    close(err_pipe[0]);
    close(err_pipe[1]);
    return r;
  }
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    const int null = open("/dev/null", O_RDWR);
    if (null >= 0) {
      dup2(null, STDIN_FILENO);
      dup2(null, STDOUT_FILENO);
    }
    dup2(err_pipe[1], STDERR_FILENO);
    execv(args[0], args.data());
    const char msg[] = "exec failed\n";
    (void)!write(STDERR_FILENO, msg, sizeof msg - 1);
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so the group exists before any kill below
  r.started = true;
  close(err_pipe[1]);
  const auto deadline = t0 + std::chrono::duration<double>(time_limit_seconds);
  std::string tail;
  bool open_pipe = true;
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (tick) tick();
    const auto now = std::chrono::steady_clock::now();
    const bool stopping = stop && stop->load();
    if (now >= deadline || stopping) {
      (now >= deadline ? r.timed_out : r.interrupted) = true;
      kill(-pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      break;
    }
    const int wait_ms = static_cast<int>(std::min<double>(
        50, std::chrono::duration<double, std::milli>(deadline - now).count() + 1));
    if (open_pipe) {
      pollfd p{err_pipe[0], POLLIN, 0};
      if (poll(&p, 1, wait_ms) > 0) {
        char buf[4096];
        const ssize_t n = read(err_pipe[0], buf, sizeof buf);
        if (n > 0) {
          tail.append(buf, static_cast<size_t>(n));
          if (tail.size() > 2 * tail_bytes) tail.erase(0, tail.size() - tail_bytes);
        } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
          open_pipe = false;
        }
      }
    } else {  // stderr closed: the child has exited or soon will
      usleep(static_cast<useconds_t>(std::min(wait_ms, 2)) * 1000);
    }
  }
  // Whatever the child (or its group) wrote last.
  kill(-pid, SIGKILL);  // stray grandchildren of the group, if any
  fcntl(err_pipe[0], F_SETFL, O_NONBLOCK);
  char buf[4096];
  for (ssize_t n; open_pipe && (n = read(err_pipe[0], buf, sizeof buf)) > 0;)
    tail.append(buf, static_cast<size_t>(n));
  close(err_pipe[0]);
  if (tail.size() > tail_bytes) tail.erase(0, tail.size() - tail_bytes);
  r.stderr_tail = tail;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = Seconds(usage.ru_utime) + Seconds(usage.ru_stime);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  // A signal meant for both (Ctrl-C to the terminal's group, scancel to a Slurm job's
  // processes, which signals them one by one) may end the child before this process has its
  // own: after a child's death by SIGINT or SIGTERM, wait up to 0.2 s for it. Either way
  // that is an interruption, not the run's failure.
  if (stop && !r.timed_out && (r.signal == SIGTERM || r.signal == SIGINT))
    for (int i = 0; i < 20 && !stop->load(); ++i) usleep(10000);
  if (stop && stop->load() && !r.ok() && !r.timed_out) r.interrupted = true;
  return r;
}

std::string QuotedCommand(const std::vector<std::string>& argv) {
  std::string out;
  for (const std::string& a : argv) {
    // Plain when a POSIX shell takes it as it is; else in single quotes, a quote in it
    // written as '\''.
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                         "0123456789_@%+=:,./-") == std::string::npos;
    std::string quoted = "'";
    for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += (out.empty() ? "" : " ") + (plain ? a : quoted + "'");
  }
  return out;
}

std::string UtcTimestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace hrad
