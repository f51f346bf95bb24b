#pragma once
// Progress of a long command on stderr: a line rewritten in place on a terminal, plain log
// lines (one every `log_every_s` seconds, and the last) when stderr is redirected, nothing
// with --quiet. One convention for every long command (tools/README.md, "Progress").
#include <chrono>
#include <functional>
#include <string>

namespace rall::core {

enum class ProgressMode {
  kLive,   // stderr is a terminal: one line, rewritten with '\r'
  kLog,    // stderr is a file or pipe: a full line now and then, no '\r'
  kQuiet,  // --quiet: no progress at all
};

// kQuiet when `quiet`, else kLive if stderr is a terminal, else kLog. RALL_PROGRESS=live|log
// overrides the terminal test (for tests and for `script`-like wrappers).
ProgressMode progress_mode(bool quiet);

// Lines read "<label> <done>/<total>  <text>  <rate>/s  elapsed ..  ETA ..", so a label names
// its unit: "track kf/net: frame", "train l12: step".
class Progress {
 public:
  // `first_done`: units already done when the command started (a resumed run), for the rate.
  Progress(std::string label, ProgressMode mode, long long first_done = 0,
           double log_every_s = 30.0);

  // `text` is the state after `done` of `total` units; the rate and time left are added.
  void update(long long done, long long total, const std::string& text = "");
  // A line of its own (a validation result, a warning), not rate-limited.
  void note(const std::string& text);
  // Ends a live line; in log mode the last update is written if it was skipped.
  void finish();

  ProgressMode mode() const { return mode_; }

 private:
  std::string line(long long done, long long total, const std::string& text) const;

  std::string label_;
  ProgressMode mode_;
  long long first_done_;
  double log_every_s_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_log_{};
  bool live_line_open_ = false;
  bool logged_last_ = true;
  std::string pending_;
};

// A (done, total) callback over one shared Progress that finishes it at done == total: the
// shape of datasets::SimulationRequest::progress.
std::function<void(int, int)> progress_callback(const std::string& label, ProgressMode mode);

}  // namespace rall::core
