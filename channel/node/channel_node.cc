#include "channel/node/channel_node.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "agents/core/base/atomic_file.h"
#include "agents/core/base/build_info.h"
#include "agents/core/base/config_error.h"
#include "idl/runtime/early_inputs.h"

#include "agents/core/record.h"
#include "agents/world/curriculum.h"
#include "agents/world/seeds.h"

namespace datri::channel {

using Clock = std::chrono::steady_clock;
using world::CurriculumDim;

namespace {
void AddCounters(StreamCounters& a, const StreamCounters& b) {
  a.offered += b.offered;
  a.transmitted += b.transmitted;
  a.dropped_loss += b.dropped_loss;
  a.dropped_overflow += b.dropped_overflow;
  a.delivered += b.delivered;
  a.discarded_stale += b.discarded_stale;
}
}  // namespace

StatsSender::StatsSender(bus::TopicPublisher<bus::ChannelStats> pub)
    : pub_(std::move(pub)), thread_([this] { Loop(); }) {}

StatsSender::~StatsSender() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void StatsSender::Send(std::vector<bus::ChannelStats> batch) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_ = std::move(batch);
    has_batch_ = true;
  }
  wake_.notify_one();
}

void StatsSender::Loop() {
  // The channel may run at a real-time policy (system.channel_realtime_priority), which this
  // thread inherits: statistics wait for the releases, not the other way round.
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  std::vector<bus::ChannelStats> batch;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return has_batch_ || stop_; });
      if (!has_batch_) return;
      batch.swap(queued_);
      has_batch_ = false;
    }
    for (const bus::ChannelStats& s : batch) pub_.Publish(s);
  }
}

ChannelNode::ChannelNode(const runtime::Scenario& scenario, bus::Bus& bus)
    : sc_(scenario),
      n_(scenario.env.num_agents),
      episode_sub_(bus.Subscriber<bus::Episode>(bus::kTopicEpisode)),
      state_sub_(bus.Subscriber<bus::AgentState>(bus::kTopicAgentState)),
      det_sub_(bus.Subscriber<bus::Detection>(bus::kTopicDetection)),
      stats_sender_(bus.Publisher<bus::ChannelStats>(bus::kTopicChannelStats)),
      step_done_pub_(bus.Publisher<bus::StepDone>(bus::kTopicStepDone)),
      episode_gate_(scenario) {
  if (sc_.system.network != runtime::Network::kEmulated)
    throw ConfigError("system.network", "datri-channel runs only with network: emulated");
  for (int dst = 0; dst < n_; ++dst) outlets_.push_back(MakeOutlet(bus, static_cast<std::uint32_t>(dst)));
  outlets_.push_back(MakeOutlet(bus, static_cast<std::uint32_t>(sc_.system.estimator_id)));
  for (int src = 0; src < n_; ++src) {
    for (int dst = 0; dst < n_; ++dst) {
      if (dst == src) continue;
      AddLink(static_cast<std::uint32_t>(src), static_cast<std::uint32_t>(dst));
    }
    AddLink(static_cast<std::uint32_t>(src), static_cast<std::uint32_t>(sc_.system.estimator_id));
  }
  // Lockstep waits on the agents' states; only the wall clock sleeps on the waker.
  if (!sc_.system.lockstep) {
    episode_sub_.WakeOnData(waker_);
    state_sub_.WakeOnData(waker_);
    det_sub_.WakeOnData(waker_);
  }
}

ChannelNode::Outlet ChannelNode::MakeOutlet(bus::Bus& bus, std::uint32_t dst) {
  const std::string partition = bus::LinkPartition(dst);
  return Outlet{bus.Publisher<bus::LinkAgentState>(bus::kTopicLinkAgentState, partition),
                bus.Publisher<bus::LinkAgentState>(bus::kTopicLinkCleanAgentState, partition),
                bus.Publisher<bus::LinkDetection>(bus::kTopicLinkDetection, partition),
                bus.Publisher<bus::LinkDetection>(bus::kTopicLinkCleanDetection, partition)};
}

void ChannelNode::AddLink(std::uint32_t src, std::uint32_t dst) {
  Link l;
  l.src = src;
  l.dst = dst;
  l.outlet = dst == static_cast<std::uint32_t>(sc_.system.estimator_id) ? static_cast<std::size_t>(n_)
                                                                        : static_cast<std::size_t>(dst);
  l.stream = std::make_unique<Stream>(sc_.env.channel.inter_agent, 0);
  links_.push_back(std::move(l));
}

void ChannelNode::StartEpisode(const bus::Episode& ep) {
  episode_ = ep;
  in_episode_ = true;
  clock_ = {ep.start_time_ns, sc_.system.time_scale};
  const auto levels = runtime::PinnedLevels(ep.curriculum_level);
  const auto estimator = static_cast<std::uint32_t>(sc_.system.estimator_id);
  for (Link& l : links_) {
    // The estimator is stream destination C in the world's seed table.
    const int dst = l.dst == estimator ? n_ : static_cast<int>(l.dst);
    l.stream->Reset(world::StreamSeed(ep.seed, static_cast<int>(l.src), dst));
    l.stream->SetDelayScale(Level(levels, CurriculumDim::kCommDelay));
    l.stream->SetDropScale(Level(levels, CurriculumDim::kCommDropout));
  }
  pairing_.Clear();
  pose_noise_.assign(static_cast<std::size_t>(n_), world::PoseNoiseProcess{});
  steps_.clear();
  next_step_ = 0;
}

bool ChannelNode::FinishEpisode(std::uint32_t episode_id) {
  Release();
  EndEpisode();
  episodes_done_ = static_cast<int>(episode_id) + 1;
  PublishStats();
  WriteReport();  // after every episode: a crash loses at most the episode under way
  return episodes_done_ >= sc_.system.episodes;
}

void ChannelNode::EndEpisode() {
  for (Link& l : links_) {
    AddCounters(l.total, l.stream->counters());
    l.stream->Reset(0);
  }
  in_episode_ = false;
}

void ChannelNode::TakeInputs() {
  const std::int64_t now_ns = runtime::WallNowNs();
  // A malformed sample is counted whatever its episode; a well-formed one of another episode
  // only when that is not a neighbour of the current one (in flight across the boundary).
  auto ok = [&](std::uint32_t agent, std::uint32_t episode, const auto& m) {
    runtime::RejectReason why = runtime::Inspect(sc_, m, now_ns);
    if (why == runtime::RejectReason::kNone && agent >= static_cast<std::uint32_t>(n_))
      why = runtime::RejectReason::kBadId;
    if (why != runtime::RejectReason::kNone) {
      rejected_.Add(why);
      return false;
    }
    if (in_episode_ && episode == episode_.episode_id) return true;
    if (in_episode_ && episode + 1 != episode_.episode_id && episode != episode_.episode_id + 1)
      rejected_.Add(runtime::RejectReason::kOtherEpisode);
    return false;
  };
  // Lockstep: a record of an episode whose start has not been read yet is kept for it
  // (idl/runtime/early_inputs.h).
  const runtime::EpisodeWindow window{in_episode_, episode_.episode_id,
                                      static_cast<std::uint32_t>(episodes_done_)};
  const auto episode_of = [](const auto& m) { return m.episode_id; };
  std::vector<bus::AgentState> states = state_sub_.Take();
  runtime::SortEarly(sc_.system.lockstep, window, states, early_states_, episode_of);
  for (const auto& s : states)
    if (ok(s.agent_id, s.episode_id, s)) pairing_.Add(s);
  std::vector<bus::Detection> dets = det_sub_.Take();
  runtime::SortEarly(sc_.system.lockstep, window, dets, early_dets_, episode_of);
  for (const auto& d : dets)
    if (ok(d.agent_id, d.episode_id, d)) pairing_.Add(d);
  const bool lockstep = sc_.system.lockstep;
  pairing_.Drain([&](const bus::AgentState& s, const bus::Detection& d) {
    if (lockstep) {
      if (s.step >= next_step_) steps_[s.step].emplace_back(s, d);
    } else {
      const std::int64_t now = runtime::WallNowNs();
      Offer(s, d, clock_.Sim(now), clock_.Sim(runtime::HeldStamp(sc_, s.header.gen_time_ns, now)));
    }
  });
}

void ChannelNode::Offer(const bus::AgentState& s, const bus::Detection& d, double now, double gen) {
  Packet p;
  p.state = s;
  p.det = d;
  const agents::AgentRecord clean = runtime::RecordFromMessages(s, d);
  p.noisy = world::NoisyRecord(sc_.env, runtime::PinnedLevels(episode_.curriculum_level), clean,
                               episode_.seed, static_cast<int>(s.agent_id), static_cast<int>(s.step),
                               pose_noise_[s.agent_id]);
  // The pre-roll copy is stamped before the episode start, so receivers tell it apart.
  Packet pre = p;
  pre.state.header.gen_time_ns = pre.det.header.gen_time_ns = clock_.Wall(-world::kPreRollS);
  for (Link& l : links_) {
    if (l.src != s.agent_id) continue;
    l.aoi_sum += l.stream->Aoi(now);
    ++l.aoi_n;
    world::OfferRecord(*l.stream, static_cast<int>(s.step), now, gen, p, pre);
  }
}

void ChannelNode::StepLockstep() {
  while (true) {
    auto it = steps_.find(next_step_);
    if (it == steps_.end() || it->second.size() < static_cast<std::size_t>(n_)) return;
    const std::uint32_t k = next_step_;
    const double t = world::StepTimeS(sc_.env, static_cast<int>(k));
    for (const auto& [s, d] : it->second) Offer(s, d, t, t);
    steps_.erase(it);
    released_.clear();
    Release(t, runtime::StepNs(sc_.env, k));
    // Every receiver learns how many packets step k brought it, none included.
    auto done = [&](std::uint32_t dst) {
      bus::StepDone m;
      m.header = {0, stats_seq_++, runtime::StepNs(sc_.env, k)};
      m.episode_id = episode_.episode_id;
      m.step = k;
      m.dst_id = dst;
      m.released = released_[dst];
      step_done_pub_.Publish(m);
    };
    for (int i = 0; i < n_; ++i) done(static_cast<std::uint32_t>(i));
    done(static_cast<std::uint32_t>(sc_.system.estimator_id));
    ++next_step_;
  }
}

void ChannelNode::Release() {
  if (!in_episode_ || sc_.system.lockstep) return;
  const std::int64_t now_ns = runtime::WallNowNs();
  Release(clock_.Sim(now_ns), now_ns);
}

void ChannelNode::Release(double now, std::int64_t now_ns) {
  for (Link& l : links_) {
    if (l.stream->Advance(now) == 0) continue;
    const Packet& p = l.stream->held();
    const double scheduled = l.stream->held_arrival_time();
    if (!sc_.system.lockstep && scheduled > 0.0)
      added_latency_ns_.Add((now - scheduled) / clock_.scale * 1e9);
    if (l.stream->held_gen_time() > -0.5) l.latency_s.Add(now - l.stream->held_gen_time());
    bus::LinkAgentState ls{l.dst, l.src, now_ns, p.state};
    bus::LinkDetection ld{l.dst, l.src, now_ns, p.det};
    Outlet& out = outlets_[l.outlet];
    out.clean_state.Publish(ls);
    out.clean_det.Publish(ld);
    runtime::WriteRecord(p.noisy, sc_.env.agent.camera, ls.state, ld.detection);
    out.state.Publish(ls);
    out.det.Publish(ld);
    ++released_[l.dst];
  }
}

void ChannelNode::WaitForInputOrRelease(std::uint64_t seen, Clock::time_point latest) {
  // The stop flag is set from a signal handler, which cannot notify: look at it every 100 ms.
  Clock::time_point deadline = std::min(latest, Clock::now() + std::chrono::milliseconds(100));
  if (in_episode_) {
    double next = std::numeric_limits<double>::infinity();
    for (const Link& l : links_) next = std::min(next, l.stream->next_arrival_time());
    if (std::isfinite(next)) {
      // One microsecond late, so that the simulated time of the wake-up is past the arrival
      // (the conversion back from the wall clock rounds).
      const std::int64_t wait_ns = clock_.Wall(next) + 1000 - runtime::WallNowNs();
      deadline = std::min(
          deadline, Clock::now() + std::chrono::nanoseconds(std::max<std::int64_t>(wait_ns, 0)));
    }
  }
  waker_->WaitUntil(seen, deadline);
}

void ChannelNode::PublishStats() {
  std::vector<bus::ChannelStats> batch;
  batch.reserve(links_.size());
  for (const Link& l : links_) {
    StreamCounters c = l.total;
    AddCounters(c, l.stream->counters());
    bus::ChannelStats s;
    s.header = {0, stats_seq_++, runtime::WallNowNs()};
    s.link = std::to_string(l.src) + "->" +
             (l.dst == static_cast<std::uint32_t>(sc_.system.estimator_id) ? std::string("estimator")
                                                                           : std::to_string(l.dst));
    s.src_id = l.src;
    s.dst_id = l.dst;
    s.sent = c.transmitted;
    s.dropped = c.dropped_loss + c.dropped_overflow;
    s.delivered = c.delivered;
    s.latency_p50_ns = static_cast<std::int64_t>(l.latency_s.Percentile(50) * 1e9);
    s.latency_p99_ns = static_cast<std::int64_t>(l.latency_s.Percentile(99) * 1e9);
    s.mean_aoi_ns = l.aoi_n ? static_cast<std::int64_t>(l.aoi_sum / l.aoi_n * 1e9) : 0;
    batch.push_back(std::move(s));
  }
  stats_sender_.Send(std::move(batch));
}

void ChannelNode::Resume() {
  namespace fs = std::filesystem;
  const fs::path out = sc_.system.output;
  if (!fs::exists(out / "channel.json")) return;
  int k = 1;
  while (fs::exists(out / ("channel." + std::to_string(k) + ".json"))) ++k;
  fs::rename(out / "channel.json", out / ("channel." + std::to_string(k) + ".json"));
  restarts_ = k;
  spdlog::info("channel: resumed; the statistics before the restart are in channel.{}.json", k);
}

void ChannelNode::WriteReport() const {
  nlohmann::json j;
  j["restarts"] = restarts_;
  j["added_latency_wall_ms"] = {{"p50", added_latency_ns_.Percentile(50) * 1e-6},
                                {"p99", added_latency_ns_.Percentile(99) * 1e-6},
                                {"n", added_latency_ns_.count()}};
  j["time_scale"] = sc_.system.time_scale;
  j["rejected_inputs"] = rejected_.total();
  j["rejected_inputs_by_reason"] = rejected_.ByName();
  for (const Link& l : links_) {
    StreamCounters c = l.total;
    AddCounters(c, l.stream->counters());
    const double mean = l.latency_s.mean();
    j["links"].push_back({{"src", l.src},
                          {"dst", l.dst},
                          {"offered", c.offered},
                          {"sent", c.transmitted},
                          {"dropped_loss", c.dropped_loss},
                          {"dropped_overflow", c.dropped_overflow},
                          {"delivered", c.delivered},
                          {"discarded_stale", c.discarded_stale},
                          {"latency_mean_ms", mean * 1e3},
                          {"latency_p50_ms", l.latency_s.Percentile(50) * 1e3},
                          {"latency_p99_ms", l.latency_s.Percentile(99) * 1e3},
                          {"mean_aoi_ms", l.aoi_n ? l.aoi_sum / l.aoi_n * 1e3 : 0.0}});
  }
  AddBuildInfo(j);
  WriteFileAtomically(std::filesystem::path(sc_.system.output) / "channel.json", j.dump(2) + "\n");
}

int ChannelNode::Run() {
  {
    const auto deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s);
    auto receivers = [&] {
      return static_cast<int>(std::count_if(outlets_.begin(), outlets_.end(),
                                            [](const Outlet& o) { return o.Matched(); }));
    };
    while (Clock::now() < deadline && !runtime::StopRequested() &&
           (receivers() < n_ + 1 || state_sub_.MatchedPublishers() < n_ ||
            (sc_.system.lockstep && step_done_pub_.MatchedSubscribers() < n_ + 1)))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    spdlog::info("channel: {} of {} receivers reading their links, {} agent writers", receivers(),
                 n_ + 1, state_sub_.MatchedPublishers());
  }
  auto next_stats = Clock::now();
  auto idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
  int code = 130;
  while (!runtime::StopRequested()) {
    const std::uint64_t seen = waker_->count();  // a sample from here on wakes the wait below
    bool done = false;
    for (const auto& ep : episode_sub_.Take()) {
      if (const auto why = episode_gate_.Check(ep, runtime::WallNowNs());
          why != runtime::RejectReason::kNone) {
        rejected_.Add(why);
        if (rejected_[why] <= 3)
          spdlog::warn("channel: Episode message refused ({}): episode {} phase {} from node {}",
                       runtime::RejectReasonName(why), ep.episode_id, ep.phase,
                       ep.header.source_id);
        continue;
      }
      if (ep.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kStart)) {
        if (in_episode_ && ep.episode_id == episode_.episode_id) {
          clock_.start_ns = episode_.start_time_ns = ep.start_time_ns;  // moved start
          continue;
        }
        if (static_cast<int>(ep.episode_id) < episodes_done_) continue;
        if (in_episode_) EndEpisode();
        StartEpisode(ep);
      } else if (in_episode_ && ep.episode_id == episode_.episode_id) {
        // Lockstep: the episode ends once its last step is complete (the agents wait for it).
        if (sc_.system.lockstep) end_after_step_ = ep.steps;
        else done = FinishEpisode(ep.episode_id);
      }
      idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
    }
    if (done) {
      code = 0;
      break;
    }
    if (Clock::now() > idle_deadline) {
      spdlog::error("channel: no episode activity for too long; is datri-target running?");
      code = 1;
      break;
    }
    TakeInputs();
    const auto step_before = next_step_;
    if (sc_.system.lockstep) StepLockstep();
    else Release();
    // A slow lockstep episode (a large team on few cores) is activity too, not only its start.
    if (next_step_ != step_before)
      idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
    if (end_after_step_ && in_episode_ && next_step_ > *end_after_step_) {
      end_after_step_.reset();
      done = FinishEpisode(episode_.episode_id);
      if (done) {
        code = 0;
        break;
      }
    }
    if (Clock::now() >= next_stats) {
      PublishStats();
      next_stats = Clock::now() + std::chrono::milliseconds(500);
    }
    if (sc_.system.lockstep) state_sub_.WaitFor(std::chrono::microseconds(200));
    else
      WaitForInputOrRelease(
          seen, std::min(next_stats, std::chrono::time_point_cast<Clock::duration>(idle_deadline)));
  }
  WriteReport();
  // Lockstep: the last step's releases and StepDone are reliable samples the estimator still
  // has to receive before the writers go.
  if (sc_.system.lockstep) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  spdlog::info(
      "channel: added latency p50 {:.3f} ms p99 {:.3f} ms (wall, {} releases); {} rejected{}",
      added_latency_ns_.Percentile(50) * 1e-6, added_latency_ns_.Percentile(99) * 1e-6,
      added_latency_ns_.count(), rejected_.total(),
      rejected_.total() ? " (" + rejected_.Summary() + ")" : std::string());
  return code;
}

}  // namespace datri::channel
