#include "deploy/launcher/run_progress.h"

#include <algorithm>
#include <mutex>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

namespace datri::deploy {

namespace {

// A spdlog sink that prints each formatted message through the progress line.
class ProgressSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit ProgressSink(ProgressLine& line) : line_(line) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t text;
    formatter_->format(msg, text);
    line_.Print(std::string_view(text.data(), text.size()));
  }
  void flush_() override {}

 private:
  ProgressLine& line_;
};

}  // namespace

RunProgress::RunProgress(const runtime::Scenario& scenario, bool tty)
    : sc_(scenario),
      line_("episodes", scenario.system.episodes, ProgressLine::Options{.tty = tty}),
      previous_(spdlog::default_logger()) {
  auto logger = std::make_shared<spdlog::logger>(previous_->name(),
                                                 std::make_shared<ProgressSink>(line_));
  logger->set_level(previous_->level());
  spdlog::set_default_logger(logger);
}

RunProgress::~RunProgress() {
  line_.Finish();
  spdlog::set_default_logger(previous_);
}

void RunProgress::NodeLine(const std::string& node, std::string_view line) {
  std::string text = node;
  text.append(" | ").append(line);
  line_.Print(text);
}

void RunProgress::Settling(double waited_s) {
  // Whole seconds: the state line changes once a second, not at every poll.
  line_.Status("settling / discovery: waiting for the first episode (" +
               std::to_string(static_cast<long>(waited_s)) + " s)");
}

void RunProgress::Episode(std::uint32_t episode, std::uint32_t step, std::string_view metrics) {
  const double steps = std::max(sc_.env.EpisodeSteps(), 1);
  line_.Update(episode + std::min(step / steps, 1.0), metrics);
}

void RunProgress::Finish(std::string_view metrics) { line_.Finish(metrics); }

}  // namespace datri::deploy
