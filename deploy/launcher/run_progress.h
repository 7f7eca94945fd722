// datri-launch's progress display: while the processes discover each other and the episode
// master settles, a "settling / discovery" state; then episodes done/total (fractional within an
// episode, from the ground truth's step) with rate, ETA and the running metrics. Every log line,
// the launcher's own and each node's (under the node's name), is printed above the progress line,
// never inside it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <spdlog/logger.h>

#include "agents/core/base/progress.h"
#include "idl/runtime/scenario.h"

namespace datri::deploy {

class RunProgress {
 public:
  // Routes the default spdlog logger (the launcher's and, with --dds inproc, the nodes') through
  // the display until destroyed.
  RunProgress(const runtime::Scenario& scenario, bool tty);
  ~RunProgress();
  RunProgress(const RunProgress&) = delete;
  RunProgress& operator=(const RunProgress&) = delete;

  // One line of a node's output.
  void NodeLine(const std::string& node, std::string_view line);
  // Before the first episode starts.
  void Settling(double waited_s);
  // Within episode `episode` (0-based), its ground truth at `step`; `metrics` trails the counts.
  void Episode(std::uint32_t episode, std::uint32_t step, std::string_view metrics);
  void Finish(std::string_view metrics);

 private:
  const runtime::Scenario& sc_;
  ProgressLine line_;
  std::shared_ptr<spdlog::logger> previous_;
};

}  // namespace datri::deploy
