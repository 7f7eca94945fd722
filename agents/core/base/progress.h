// Progress of a long job on stderr, for people and for log files alike: on a terminal one line
// that redraws in place (done/total, rate, ETA); elsewhere (a pipe, a CI log) whole lines at
// every tenth of the job and at least every `plain_every_s`, so a log shows the job advancing
// without a line per item. Log lines printed through Print() never land inside the progress line.
//
//   ProgressLine p("episodes", 200, {.tty = isatty(STDERR_FILENO)});
//   for (...) p.Update(done);       // cheap: prints only when due
//   p.Finish();
#pragma once

#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

namespace datri {

// Rate over the items done since the first update, and the time left at that rate.
struct ProgressEstimate {
  double rate = 0.0;    // items per second; 0 while unknown
  double eta_s = -1.0;  // seconds to `total`; < 0 while unknown
};
ProgressEstimate EstimateProgress(double done_at_start, double done, double elapsed_s,
                                  double total);

// "1m05s", "2h03m"; "--" when unknown (negative, not finite or beyond about four months).
std::string FormatDuration(double s);
// Items per second with three significant digits: "2.50/s", "0.0493/s", "1234/s".
std::string FormatRate(double per_s);
// "episodes 25/100 (25%) | 2.50/s | ETA 0m30s"; `done` shows whole items done.
std::string FormatProgress(std::string_view what, double done, double total,
                           const ProgressEstimate& e);

class ProgressLine {
 public:
  struct Options {
    bool tty = false;             // redraw one line in place (else plain lines)
    double redraw_s = 0.25;       // at most this often on a terminal [s]
    double plain_every_s = 10.0;  // plain mode: a line at least this often [s]
    double plain_every_frac = 0.1;  // plain mode: and at every such fraction of the total
  };
  using Now = std::function<double()>;  // monotonic seconds

  ProgressLine(std::string what, double total, Options options, std::FILE* out = stderr,
               Now now = {});
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // `done` items of `total` (may be fractional); `extra` is appended after " | ".
  void Update(double done, std::string_view extra = {});
  // A state without counts, e.g. "settling / discovery"; the rate starts at the next Update.
  void Status(std::string_view text);
  // A whole log line (newline added when missing), printed above the progress line.
  void Print(std::string_view line);
  // The final counts (always printed) and, on a terminal, the end of the line.
  void Finish(std::string_view extra = {});

 private:
  std::string Line(double done, std::string_view extra) const;
  void Show(const std::string& line, double now);

  const std::string what_;
  const double total_;
  const Options opt_;
  std::FILE* out_;
  Now now_;
  std::mutex mutex_;  // Print may come from other threads (log sinks)
  bool started_ = false;
  double t0_ = 0.0, done0_ = 0.0, last_done_ = 0.0;
  double last_show_ = -1e300;
  double next_frac_ = 0.0;  // plain mode: the next fraction of the total that prints
  std::string shown_;       // the line on screen (terminal) or last printed
  std::string status_;
  bool finished_ = false;
};

}  // namespace datri
