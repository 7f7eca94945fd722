#include "deploy/plot/gnuplot.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "deploy/plot/csv_table.h"

namespace datri::plot {

namespace fs = std::filesystem;

GnuplotMissing::GnuplotMissing()
    : std::runtime_error("datri-plot needs gnuplot (apt-get install gnuplot-nox)") {}

bool IsSvg(const FigureOptions& o) { return o.svg || fs::path(o.output).extension() == ".svg"; }

void ValidateFigureOptions(const FigureOptions& o) {
  if (o.output.empty()) throw PlotError("--output: an output file is required");
  if (o.width < 100 || o.width > 10000)
    throw PlotError("--width: " + std::to_string(o.width) + " must be in 100..10000");
  if (o.height < 100 || o.height > 10000)
    throw PlotError("--height: " + std::to_string(o.height) + " must be in 100..10000");
}

std::string FindGnuplot() {
  if (const char* env = std::getenv("DATRI_GNUPLOT"); env && *env) {
    if (access(env, X_OK) == 0) return env;
    throw GnuplotMissing();
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / "gnuplot";
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw GnuplotMissing();
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else if (c == '\n' || c == '\r')
      out += ' ';  // a newline would end the command
    else
      out += c;
  }
  return out + "'";
}

std::string TerminalCommands(const FigureOptions& o) {
  std::ostringstream s;
  const std::string size = std::to_string(o.width) + "," + std::to_string(o.height);
  s << "set encoding utf8\n";
  if (IsSvg(o))
    s << "set terminal svg size " << size
      << " fixed noenhanced font 'Sans,10' background '#ffffff'\n";
  else
    s << "set terminal pngcairo size " << size << " noenhanced font 'Sans,10' linewidth 1.5\n";
  s << "set output " << Quote(o.output) << "\n"
    << "set grid lc rgb '#d0d0d0'\nset key top right box opaque\nset style line 1 lw 2\n";
  return s.str();
}

std::string DataBlock(const std::string& name, const std::vector<std::vector<double>>& rows) {
  std::ostringstream s;
  s.precision(10);
  s << "$" << name << " << EOD\n";
  for (const auto& r : rows) {
    bool finite = true;
    for (double v : r) finite = finite && std::isfinite(v);
    if (!finite) continue;
    for (std::size_t k = 0; k < r.size(); ++k) s << (k ? " " : "") << r[k];
    s << "\n";
  }
  s << "EOD\n";
  return s.str();
}

namespace {

// Writes the script to gnuplot's stdin; gnuplot's stderr goes to `err_path`. Returns the status.
int Pipe(const std::string& gnuplot, const std::string& script, const std::string& err_path) {
  int fds[2];
  if (pipe(fds) != 0) throw PlotError("cannot create a pipe to gnuplot");
  const pid_t pid = fork();
  if (pid < 0) throw PlotError("cannot start gnuplot (fork failed)");
  if (pid == 0) {
    dup2(fds[0], STDIN_FILENO);
    close(fds[0]);
    close(fds[1]);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (err >= 0) dup2(err, STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDOUT_FILENO);
    execl(gnuplot.c_str(), gnuplot.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[0]);
  // gnuplot exiting early must fail this figure, not kill the caller.
  const auto old = signal(SIGPIPE, SIG_IGN);
  std::size_t done = 0;
  while (done < script.size()) {
    const ssize_t n = write(fds[1], script.data() + done, script.size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  close(fds[1]);
  signal(SIGPIPE, old);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

std::string ReadAll(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return "";
  std::string s;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, f)) s.append(buf, n);
  std::fclose(f);
  return s;
}

}  // namespace

void RunGnuplot(const std::string& script, const std::string& output) {
  const std::string gnuplot = FindGnuplot();
  if (const fs::path dir = fs::path(output).parent_path(); !dir.empty())
    fs::create_directories(dir);
  fs::remove(output);
  char err_path[] = "/tmp/datri-plot-XXXXXX";
  const int fd = mkstemp(err_path);
  if (fd < 0) throw PlotError("cannot create a temporary file for gnuplot's messages");
  close(fd);
  const int status = Pipe(gnuplot, script, err_path);
  const std::string messages = ReadAll(err_path);
  fs::remove(err_path);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok || !fs::exists(output) || fs::file_size(output) == 0)
    throw PlotError(output + ": gnuplot failed" +
                    (WIFEXITED(status) ? " (exit " + std::to_string(WEXITSTATUS(status)) + ")"
                                       : std::string(" (killed)")) +
                    (messages.empty() ? std::string() : ":\n" + messages));
}

}  // namespace datri::plot
