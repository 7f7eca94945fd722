#include "agents/core/base/progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace datri {

namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string Printf(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

}  // namespace

ProgressEstimate EstimateProgress(double done_at_start, double done, double elapsed_s,
                                  double total) {
  ProgressEstimate e;
  if (!(elapsed_s > 0.0) || !(done > done_at_start)) return e;
  e.rate = (done - done_at_start) / elapsed_s;
  e.eta_s = std::max(total - done, 0.0) / e.rate;
  return e;
}

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0.0 || s > 1e7) return "--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

std::string FormatRate(double r) {
  if (!std::isfinite(r) || r <= 0.0) return "--/s";
  if (r >= 100.0) return Printf("%.0f/s", r);
  if (r >= 10.0) return Printf("%.1f/s", r);
  if (r >= 1.0) return Printf("%.2f/s", r);
  return Printf("%.3g/s", r);
}

std::string FormatProgress(std::string_view what, double done, double total,
                           const ProgressEstimate& e) {
  // A whole item shows as done only once it is: 2.999 of 3 episodes is "2/3".
  const double whole = std::floor(std::clamp(done, 0.0, std::max(total, 0.0)) + 1e-9);
  const double pct = total > 0.0 ? 100.0 * std::clamp(done / total, 0.0, 1.0) : 0.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.*s %.0f/%.0f (%.0f%%) | %s | ETA %s",
                static_cast<int>(what.size()), what.data(), whole, total, std::floor(pct),
                FormatRate(e.rate).c_str(), FormatDuration(e.eta_s).c_str());
  return buf;
}

ProgressLine::ProgressLine(std::string what, double total, Options options, std::FILE* out,
                           Now now)
    : what_(std::move(what)),
      total_(total),
      opt_(options),
      out_(out),
      now_(now ? std::move(now) : Now(SteadySeconds)) {}

std::string ProgressLine::Line(double done, std::string_view extra) const {
  const double now = now_();
  std::string line = FormatProgress(what_, done, total_, EstimateProgress(done0_, done, now - t0_, total_));
  if (!extra.empty()) line.append(" | ").append(extra);
  return line;
}

void ProgressLine::Show(const std::string& line, double now) {
  if (opt_.tty) std::fprintf(out_, "\r\033[K%s", line.c_str());
  else std::fprintf(out_, "%s\n", line.c_str());
  std::fflush(out_);
  shown_ = line;
  last_show_ = now;
}

void ProgressLine::Update(double done, std::string_view extra) {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  const double now = now_();
  if (!started_) {
    started_ = true;
    t0_ = now;
    done0_ = done;
    status_.clear();
  }
  last_done_ = done;
  const double frac = total_ > 0.0 ? done / total_ : 0.0;
  bool due;
  if (opt_.tty) {
    due = now - last_show_ >= opt_.redraw_s || done >= total_;
  } else {
    due = now - last_show_ >= opt_.plain_every_s || frac >= next_frac_;
  }
  if (!due) return;
  Show(Line(done, extra), now);
  if (!opt_.tty && opt_.plain_every_frac > 0.0)
    next_frac_ = (std::floor(frac / opt_.plain_every_frac + 1e-9) + 1.0) * opt_.plain_every_frac;
}

void ProgressLine::Status(std::string_view text) {
  std::lock_guard lock(mutex_);
  if (finished_ || text == status_) return;
  const double now = now_();
  // Plain lines: a new state at once, the same state again only every plain_every_s.
  const bool same_kind = !status_.empty();
  if (opt_.tty ? now - last_show_ < opt_.redraw_s && same_kind
               : same_kind && now - last_show_ < opt_.plain_every_s)
    return;
  started_ = false;
  status_ = std::string(text);
  Show(status_, now);
}

void ProgressLine::Print(std::string_view line) {
  std::lock_guard lock(mutex_);
  const bool newline = !line.empty() && line.back() == '\n';
  const int n = static_cast<int>(line.size());
  if (opt_.tty && !finished_ && !shown_.empty()) {
    std::fprintf(out_, "\r\033[K%.*s%s%s", n, line.data(), newline ? "" : "\n", shown_.c_str());
  } else {
    std::fprintf(out_, "%.*s%s", n, line.data(), newline ? "" : "\n");
  }
  std::fflush(out_);
}

void ProgressLine::Finish(std::string_view extra) {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (started_) {
    const std::string line = Line(last_done_, extra);
    if (opt_.tty) std::fprintf(out_, "\r\033[K%s\n", line.c_str());
    else if (line != shown_) std::fprintf(out_, "%s\n", line.c_str());
  } else if (opt_.tty && !shown_.empty()) {
    std::fprintf(out_, "\n");
  }
  std::fflush(out_);
}

}  // namespace datri
