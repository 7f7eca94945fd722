// The nodes datri-launch runs: each a process (fork + exec of its binary) or, with --dds inproc,
// a thread of datri-launch running the same node class. One interface for both: start, poll,
// ask to stop, end. A process's stdout and stderr come back through a pipe, line by line, so
// that the launcher prints whole lines under the node's name and keeps its progress line intact.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace datri::deploy {

struct Child {
  std::string name;
  std::vector<std::string> argv;  // a process: its command line
  std::string dds;
  std::function<int()> body;      // a thread: the node's run, returning its exit code
  pid_t pid = -1;
  std::thread thread;
  std::shared_ptr<std::atomic<int>> code;  // the thread's exit code, -1 while it runs
  bool exited = false;
  int status = 0;  // waitpid status (a thread's exit code encoded the same way)
  int output_fd = -1;       // a process: the read end of its stdout + stderr pipe
  std::string output_tail;  // what came after its last newline
  int restarts = 0;         // times RestartChild started it again
};

// Starts `c`; a process gets DATRI_DDS (its vendor) and DATRI_DDS_DOMAIN in its environment.
void StartChild(Child& c, std::uint32_t domain_id);
// Starts again a process `c` that has ended (its output read to the end), with --resume so that
// it continues its results and rejoins the run (idl/runtime/node_support.h, NodeArgs::resume).
// A thread cannot be restarted: throws std::logic_error.
void RestartChild(Child& c, std::uint32_t domain_id);
// True once `c` has ended (then c.exited and c.status are set); never blocks.
bool PollChild(Child& c);
// Asks `c` to stop: SIGTERM to a process, the stop flag (as a signal sets it) for a thread.
void StopChild(Child& c);
// Ends `c` that did not stop when asked: SIGKILL to a process. A thread cannot be killed and
// uses the launcher's objects, so for a thread this ends the whole process with exit code 1.
void KillChild(Child& c);
// Calls `line` with every whole line `c` has written since the last call (never blocks); once its
// pipe is closed, the unterminated rest too.
void ReadChildOutput(Child& c, const std::function<void(std::string_view)>& line);
// "exit code N" or "signal NAME" of a waitpid status.
std::string DescribeStatus(int status);

}  // namespace datri::deploy
