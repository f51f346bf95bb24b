#include "rall/core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace rall::core {
namespace {

constexpr double kLiveRefreshS = 0.1;  // a terminal line is redrawn at most 10 times a second

std::string duration_text(double s) {
  char buffer[32];
  if (s >= 3600)
    std::snprintf(buffer, sizeof buffer, "%dh%02dm", static_cast<int>(s / 3600),
                  static_cast<int>(s / 60) % 60);
  else if (s >= 60)
    std::snprintf(buffer, sizeof buffer, "%dm%02ds", static_cast<int>(s / 60),
                  static_cast<int>(s) % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%.0fs", s);
  return buffer;
}

}  // namespace

ProgressMode progress_mode(bool quiet) {
  if (quiet) return ProgressMode::kQuiet;
  if (const char* forced = std::getenv("RALL_PROGRESS")) {
    if (std::strcmp(forced, "live") == 0) return ProgressMode::kLive;
    if (std::strcmp(forced, "log") == 0) return ProgressMode::kLog;
  }
  return ::isatty(STDERR_FILENO) ? ProgressMode::kLive : ProgressMode::kLog;
}

Progress::Progress(std::string label, ProgressMode mode, long long first_done, double log_every_s)
    : label_(std::move(label)), mode_(mode), first_done_(first_done), log_every_s_(log_every_s) {}

std::string Progress::line(long long done, long long total, const std::string& text) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = (done - first_done_) / std::max(elapsed, 1e-9);
  std::string out = label_ + " " + std::to_string(done) + "/" + std::to_string(total);
  if (!text.empty()) out += "  " + text;
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "  %.2f/s  elapsed %s  ETA %s", rate,
                duration_text(elapsed).c_str(),
                duration_text((total - done) / std::max(rate, 1e-9)).c_str());
  return out + buffer;
}

void Progress::update(long long done, long long total, const std::string& text) {
  if (mode_ == ProgressMode::kQuiet) return;
  const std::string current = line(done, total, text);
  const auto now = std::chrono::steady_clock::now();
  if (mode_ == ProgressMode::kLive) {
    if (live_line_open_ && done != total &&
        std::chrono::duration<double>(now - last_log_).count() < kLiveRefreshS)
      return;
    last_log_ = now;
    std::fprintf(stderr, "\r%s   ", current.c_str());
    std::fflush(stderr);
    live_line_open_ = true;
    return;
  }
  const bool first = last_log_ == std::chrono::steady_clock::time_point{};
  if (first || done == total ||
      std::chrono::duration<double>(now - last_log_).count() >= log_every_s_) {
    std::fprintf(stderr, "%s\n", current.c_str());
    last_log_ = now;
    logged_last_ = true;
  } else {
    pending_ = current;
    logged_last_ = false;
  }
}

void Progress::note(const std::string& text) {
  if (mode_ == ProgressMode::kQuiet) return;
  if (live_line_open_) std::fprintf(stderr, "\n");
  live_line_open_ = false;
  std::fprintf(stderr, "%s\n", text.c_str());
}

void Progress::finish() {
  if (mode_ == ProgressMode::kLive && live_line_open_) std::fprintf(stderr, "\n");
  if (mode_ == ProgressMode::kLog && !logged_last_) std::fprintf(stderr, "%s\n", pending_.c_str());
  live_line_open_ = false;
  logged_last_ = true;
}

std::function<void(int, int)> progress_callback(const std::string& label, ProgressMode mode) {
  auto progress = std::make_shared<Progress>(label, mode);
  return [progress](int done, int total) {
    progress->update(done, total);
    if (done == total) progress->finish();
  };
}

}  // namespace rall::core
