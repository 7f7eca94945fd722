// What the C++ integration tests share: running datri-launch as a child process with a wall-clock
// limit, temporary output folders, JSON files, and sample statistics.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace datri::integration {

// A fresh folder under $TMPDIR (or /tmp), removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Runs `argv` (argv[0] is the executable path) with stdout and stderr appended to `log_file`.
// The child gets its own process group; past `timeout_s` the group is sent SIGTERM, then SIGKILL
// after 5 s. Returns the exit code, 128 + signal for a signalled child, or -1 on a timeout.
int RunProcess(const std::vector<std::string>& argv, const std::string& log_file, double timeout_s);

// Starts `argv` like RunProcess without waiting; returns the child's pid.
int StartProcess(const std::vector<std::string>& argv, const std::string& log_file);
// Non-blocking: true once the child has exited; `code` as RunProcess returns it.
bool ProcessDone(int pid, int* code);
// SIGTERM to the child's process group, SIGKILL after 5 s, and reaps the child.
void StopProcess(int pid);

nlohmann::json ReadJson(const std::string& file);
// Last `lines` lines of a text file (for failure messages).
std::string TailOfFile(const std::string& file, int lines);

struct SampleStats {
  int n = 0;
  double mean = 0.0;
  double var = 0.0;  // unbiased sample variance (0 when n < 2)
  double Se() const;  // standard error of the mean, sqrt(var / n)
};
SampleStats Stats(const std::vector<double>& x);

// Percentile (0..100) by linear interpolation between order statistics of an unsorted sample.
double PercentileOf(std::vector<double> x, double pct);

}  // namespace datri::integration
