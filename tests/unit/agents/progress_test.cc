// The progress line (agents/core/base/progress.h): rate, ETA and their text against values worked
// out by hand, and what reaches the stream on a terminal and in a log, on an injected clock.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "agents/core/base/progress.h"

namespace datri {
namespace {

TEST(Progress, RateAndEtaCountOnlyTheItemsSinceTheFirstUpdate) {
  // 25 of 100 in 10 s: 2.5/s, 75 left -> 30 s.
  ProgressEstimate e = EstimateProgress(0, 25, 10, 100);
  EXPECT_DOUBLE_EQ(e.rate, 2.5);
  EXPECT_DOUBLE_EQ(e.eta_s, 30.0);
  // Started at 20 (a resumed job): 30 more in 15 s = 2/s, 30 left -> 15 s.
  e = EstimateProgress(20, 50, 15, 80);
  EXPECT_DOUBLE_EQ(e.rate, 2.0);
  EXPECT_DOUBLE_EQ(e.eta_s, 15.0);
  // Nothing done yet, or no time passed: unknown, not infinite or zero.
  for (const ProgressEstimate u : {EstimateProgress(5, 5, 10, 100), EstimateProgress(0, 5, 0, 100)}) {
    EXPECT_EQ(u.rate, 0.0);
    EXPECT_LT(u.eta_s, 0.0);
  }
  // Past the total: nothing left.
  EXPECT_DOUBLE_EQ(EstimateProgress(0, 12, 4, 10).eta_s, 0.0);
}

TEST(Progress, DurationsAndRatesAsText) {
  EXPECT_EQ(FormatDuration(0), "0m00s");
  EXPECT_EQ(FormatDuration(65), "1m05s");
  EXPECT_EQ(FormatDuration(59.6), "1m00s");
  EXPECT_EQ(FormatDuration(3600 + 180 + 29), "1h03m");
  EXPECT_EQ(FormatDuration(-1), "--");
  EXPECT_EQ(FormatDuration(NAN), "--");
  EXPECT_EQ(FormatDuration(2e7), "--");
  EXPECT_EQ(FormatRate(2.5), "2.50/s");
  EXPECT_EQ(FormatRate(35.24), "35.2/s");
  EXPECT_EQ(FormatRate(0.04934), "0.0493/s");
  EXPECT_EQ(FormatRate(1234.4), "1234/s");
  EXPECT_EQ(FormatRate(0), "--/s");
  EXPECT_EQ(FormatProgress("episodes", 25, 100, {2.5, 30}),
            "episodes 25/100 (25%) | 2.50/s | ETA 0m30s");
  // An item counts as done only once it is.
  EXPECT_EQ(FormatProgress("episodes", 2.999, 3, {}), "episodes 2/3 (99%) | --/s | ETA --");
}

// What a ProgressLine writes, read back from a temporary file.
class Captured {
 public:
  Captured() : f_(std::tmpfile()) {}
  ~Captured() { std::fclose(f_); }
  std::FILE* file() { return f_; }
  std::string Text() {
    std::fflush(f_);
    std::string s;
    std::rewind(f_);
    for (int c; (c = std::fgetc(f_)) != EOF;) s.push_back(static_cast<char>(c));
    return s;
  }

 private:
  std::FILE* f_;
};

TEST(Progress, PlainLinesAtEveryTenthAndAtLeastEveryPeriod) {
  Captured out;
  double t = 0;
  ProgressLine p("episodes", 100, {.tty = false, .plain_every_s = 10, .plain_every_frac = 0.1},
                 out.file(), [&] { return t; });
  p.Update(0);                 // the start: printed
  t = 1, p.Update(5);          // neither a tenth nor 10 s
  t = 2, p.Update(10);         // the first tenth: 5/s, 90 left -> 18 s
  t = 3, p.Update(12);         // not yet
  t = 13, p.Update(15);        // 11 s since the last line: 15/13 s = 1.15/s, 85 left -> 73.7 s
  t = 20, p.Update(100);       // the end: 5/s
  p.Finish();                  // the same line: not repeated
  EXPECT_EQ(out.Text(),
            "episodes 0/100 (0%) | --/s | ETA --\n"
            "episodes 10/100 (10%) | 5.00/s | ETA 0m18s\n"
            "episodes 15/100 (15%) | 1.15/s | ETA 1m14s\n"
            "episodes 100/100 (100%) | 5.00/s | ETA 0m00s\n");
}

TEST(Progress, OneRedrawnLineOnATerminalWithLogLinesAboveIt) {
  Captured out;
  double t = 0;
  ProgressLine p("episodes", 10, {.tty = true, .redraw_s = 0.25}, out.file(), [&] { return t; });
  p.Update(0);
  t = 0.1, p.Update(1);  // within 0.25 s of the last redraw
  t = 0.5, p.Update(2, "rmse 1.5 m");  // 4/s, 8 left -> 2 s
  t = 0.6, p.Print("agent_0: hello");
  t = 1.0, p.Finish("rmse 1.5 m");  // 2 in 1 s, 8 left -> 4 s
  const std::string clear = "\r\033[K";
  const std::string at_half = "episodes 2/10 (20%) | 4.00/s | ETA 0m02s | rmse 1.5 m";
  EXPECT_EQ(out.Text(), clear + "episodes 0/10 (0%) | --/s | ETA --" + clear + at_half + clear +
                            "agent_0: hello\n" + at_half + clear +
                            "episodes 2/10 (20%) | 2.00/s | ETA 0m04s | rmse 1.5 m\n");
}

TEST(Progress, AStatusPrecedesTheCountsAndTheRateStartsAfterIt) {
  Captured out;
  double t = 0;
  ProgressLine p("episodes", 4, {.tty = false, .plain_every_s = 10}, out.file(), [&] { return t; });
  p.Status("settling / discovery");
  t = 5, p.Status("settling / discovery");  // unchanged: not repeated
  t = 30, p.Update(0);                      // the first episode starts: the rate's origin
  t = 40, p.Update(1);                      // 1 in 10 s = 0.1/s, 3 left -> 30 s
  p.Print("a log line");
  EXPECT_EQ(out.Text(),
            "settling / discovery\n"
            "episodes 0/4 (0%) | --/s | ETA --\n"
            "episodes 1/4 (25%) | 0.1/s | ETA 0m30s\n"
            "a log line\n");
}

}  // namespace
}  // namespace datri
