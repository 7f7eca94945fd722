#include "tests/integration/launch_support.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace datri::integration {

TempDir::TempDir(const std::string& prefix) {
  const char* base = std::getenv("TMPDIR");
  std::string templ = std::string(base && *base ? base : "/tmp") + "/" + prefix + "-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + templ);
  path_ = buf.data();
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

int StartProcess(const std::vector<std::string>& argv, const std::string& log_file) {
  if (argv.empty()) throw std::invalid_argument("StartProcess: empty argv");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent, so the group exists before any kill
  return static_cast<int>(pid);
}

namespace {
int CodeOf(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}
}  // namespace

bool ProcessDone(int pid, int* code) {
  int status = 0;
  const pid_t r = waitpid(pid, &status, WNOHANG);
  if (r == 0) return false;
  *code = r == pid ? CodeOf(status) : -1;
  return true;
}

void StopProcess(int pid) {
  kill(-pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  int code = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (ProcessDone(pid, &code)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(-pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

int RunProcess(const std::vector<std::string>& argv, const std::string& log_file, double timeout_s) {
  const int pid = StartProcess(argv, log_file);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int code = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (ProcessDone(pid, &code)) return code;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  StopProcess(pid);
  return -1;
}

nlohmann::json ReadJson(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file);
  return nlohmann::json::parse(in);
}

std::string TailOfFile(const std::string& file, int lines) {
  std::ifstream in(file);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const std::string& l : last) out += l + "\n";
  return out;
}

double SampleStats::Se() const { return n > 0 ? std::sqrt(var / n) : 0.0; }

SampleStats Stats(const std::vector<double>& x) {
  SampleStats s;
  s.n = static_cast<int>(x.size());
  if (s.n == 0) return s;
  for (double v : x) s.mean += v / s.n;
  if (s.n < 2) return s;
  for (double v : x) s.var += (v - s.mean) * (v - s.mean);
  s.var /= (s.n - 1);
  return s;
}

double PercentileOf(std::vector<double> x, double pct) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const double pos = pct / 100.0 * static_cast<double>(x.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= x.size()) return x.back();
  const double f = pos - static_cast<double>(i);
  return x[i] * (1.0 - f) + x[i + 1] * f;
}

}  // namespace datri::integration
