// Progress bar and ETA.
#include "bench/sweep_progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hrad {

std::string FormatDuration(double s) {
  if (!std::isfinite(s)) return "?";
  const long long t = std::llround(std::max(0.0, s));
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, t % 3600 / 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%llds", t);
  return buf;
}

SweepProgress::SweepProgress(const SweepPlan& plan, std::vector<int> pending, bool quiet, FILE* out,
                             std::chrono::steady_clock::duration heartbeat)
    : plan_(plan),
      pending_(std::move(pending)),
      quiet_(quiet),
      tty_(isatty(fileno(out))),
      out_(out),
      total_(int(pending_.size())),
      heartbeat_(heartbeat),
      sum_by_setting_(plan.settings.size(), 0.0),
      count_by_setting_(plan.settings.size(), 0) {}

SweepProgress::~SweepProgress() { Done(); }

double SweepProgress::EtaSeconds() const {
  if (count_all_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const double mean_all = sum_all_ / count_all_;
  double eta = 0;
  for (int r : pending_) {
    const int s = plan_.runs[r].setting;
    double t = count_by_setting_[s] ? sum_by_setting_[s] / count_by_setting_[s] : mean_all;
    if (plan_.runs[r].cachegrind)  // valgrind: measured once one has finished, else a guess
      t = cachegrind_count_ ? cachegrind_sum_ / cachegrind_count_ : kCachegrindSlowdown * t;
    if (r == current_)  // the one running now: what is left of it
      t = std::max(
          0.0, t - std::chrono::duration<double>(std::chrono::steady_clock::now() - current_start_)
                       .count());
    eta += t;
  }
  return eta;
}

void SweepProgress::Start(int run) {
  current_ = run;
  current_start_ = last_draw_ = std::chrono::steady_clock::now();
  if (tty_ && !quiet_) Draw();
}

void SweepProgress::Tick() {
  if (quiet_ || current_ < 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ >= std::chrono::milliseconds(250)) Draw();
    return;
  }
  if (now - last_draw_ < heartbeat_) return;
  last_draw_ = now;
  std::fprintf(out_, "sweep: [%d/%d] %s: running for %s, ETA %s\n", done_, total_,
               plan_.runs[current_].id.c_str(),
               FormatDuration(std::chrono::duration<double>(now - current_start_).count()).c_str(),
               FormatDuration(EtaSeconds()).c_str());
  std::fflush(out_);
}

void SweepProgress::Finish(int run, bool ok, double seconds, const std::string& what) {
  const PlannedRun& p = plan_.runs[run];
  if (ok && p.cachegrind) {
    cachegrind_sum_ += seconds;
    ++cachegrind_count_;
  }
  if (ok && !p.cachegrind) {  // cachegrind runs are ~50x slower: not an estimate for others
    sum_by_setting_[p.setting] += seconds;
    ++count_by_setting_[p.setting];
    sum_all_ += seconds;
    ++count_all_;
  }
  pending_.erase(std::remove(pending_.begin(), pending_.end(), run), pending_.end());
  current_ = -1;
  ++done_;
  if (!ok) ++failed_;
  if (quiet_) return;
  if (tty_) {
    if (!ok) Note("sweep: " + p.id + ": " + what);
    Draw();
  } else {
    std::fprintf(out_, "sweep: [%d/%d] %s: %s, %.2f s, ETA %s\n", done_, total_, p.id.c_str(),
                 what.c_str(), seconds, FormatDuration(EtaSeconds()).c_str());
    std::fflush(out_);
  }
}

void SweepProgress::Note(const std::string& line) {
  if (quiet_) return;
  Clear();
  std::fprintf(out_, "%s\n", line.c_str());
  if (tty_ && current_ >= 0) Draw();
  std::fflush(out_);
}

void SweepProgress::Clear() {
  if (drawn_) std::fputs("\r\033[K", out_);
  drawn_ = false;
}

void SweepProgress::Draw() {
  last_draw_ = std::chrono::steady_clock::now();
  constexpr int kWidth = 24;
  const int filled = total_ ? done_ * kWidth / total_ : kWidth;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::string line = "sweep: [" + bar + "] " + std::to_string(done_) + "/" + std::to_string(total_);
  if (failed_) line += ", " + std::to_string(failed_) + " failed";
  line += ", ETA " + FormatDuration(EtaSeconds());
  if (current_ >= 0) line += "  " + plan_.runs[current_].id;
  if (line.size() > 118) line.resize(118);
  Clear();
  std::fputs(line.c_str(), out_);
  drawn_ = true;
  std::fflush(out_);
}

void SweepProgress::Done() {
  if (drawn_) {
    std::fputc('\n', out_);
    drawn_ = false;
  }
}

}  // namespace hrad
