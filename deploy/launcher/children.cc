#include "deploy/launcher/children.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "idl/runtime/node_support.h"

namespace datri::deploy {

void StartChild(Child& c, std::uint32_t domain_id) {
  if (c.body) {
    c.code = std::make_shared<std::atomic<int>>(-1);
    c.thread = std::thread([body = c.body, code = c.code, name = c.name] {
      int rc = 1;
      try {
        rc = body();
      } catch (const std::exception& e) {
        spdlog::error("{}: {}", name, e.what());
      }
      code->store(rc);
    });
    spdlog::info("started {} (thread, inproc)", c.name);
    return;
  }
  std::vector<char*> argv;
  for (auto& a : c.argv) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fd[2];
  if (pipe2(pipe_fd, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed for " + c.name);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    dup2(pipe_fd[1], STDOUT_FILENO);
    dup2(pipe_fd[1], STDERR_FILENO);
    setenv("DATRI_DDS", c.dds.c_str(), 1);
    setenv("DATRI_DDS_DOMAIN", std::to_string(domain_id).c_str(), 1);
    execv(argv[0], argv.data());
    std::perror("execv");
    _exit(127);
  }
  close(pipe_fd[1]);
  fcntl(pipe_fd[0], F_SETFL, fcntl(pipe_fd[0], F_GETFL) | O_NONBLOCK);
  c.output_fd = pipe_fd[0];
  c.pid = pid;
  spdlog::info("started {} (pid {}, {})", c.name, pid, c.dds);
}

void RestartChild(Child& c, std::uint32_t domain_id) {
  if (c.body) throw std::logic_error("a node thread cannot be restarted: " + c.name);
  if (c.output_fd >= 0) close(c.output_fd);
  c.output_fd = -1;
  c.output_tail.clear();
  c.exited = false;
  c.status = 0;
  c.pid = -1;
  if (std::find(c.argv.begin(), c.argv.end(), "--resume") == c.argv.end())
    c.argv.push_back("--resume");
  ++c.restarts;
  StartChild(c, domain_id);
}

bool PollChild(Child& c) {
  if (c.exited) return true;
  int status = 0;
  if (c.code) {
    const int rc = c.code->load();
    if (rc < 0) return false;
    c.thread.join();
    status = W_EXITCODE(rc, 0);
  } else if (waitpid(c.pid, &status, WNOHANG) != c.pid) {
    return false;
  }
  c.exited = true;
  c.status = status;
  return true;
}

void StopChild(Child& c) {
  if (c.exited) return;
  if (c.code) runtime::RequestStop();
  else kill(c.pid, SIGTERM);
}

void KillChild(Child& c) {
  if (c.exited) return;
  if (!c.code) {
    kill(c.pid, SIGKILL);
    return;
  }
  spdlog::error("{} did not stop within 5 s; exiting", c.name);
  std::_Exit(1);
}

void ReadChildOutput(Child& c, const std::function<void(std::string_view)>& line) {
  if (c.output_fd < 0) return;
  char buf[4096];
  while (true) {
    const ssize_t n = read(c.output_fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;  // EAGAIN: nothing more for now
    if (n == 0) {      // the process and its copies of the pipe are gone
      close(c.output_fd);
      c.output_fd = -1;
      if (!c.output_tail.empty()) line(c.output_tail);
      c.output_tail.clear();
      break;
    }
    c.output_tail.append(buf, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl; (nl = c.output_tail.find('\n', start)) != std::string::npos; start = nl + 1)
      line(std::string_view(c.output_tail).substr(start, nl - start));
    c.output_tail.erase(0, start);
  }
}

std::string DescribeStatus(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("signal ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

}  // namespace datri::deploy
