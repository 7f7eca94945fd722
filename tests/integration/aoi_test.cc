// Age of Information of the distributed system against the configured channel.
//
// The main scenario (deploy/scenarios/default.yaml: inter-agent profile interval U[33, 100] ms,
// lognormal latency mean 100 ms std 30 ms, Bernoulli loss 0.1) runs through datri-launch while
// this process listens on the bus:
//   datri/target_estimate      AoI per agent as the estimator saw it when scoring each step;
//   datri/link/agent_state     packets the channel releases to agent 0 (from agent 1), with their
//                              generation and release times: the record agent 0 holds;
//   datri/transition           agent 0's own observation, whose mate block carries the AoI of
//                              agent 1's record as the agent computed it (AoI / aoi_scale);
//   datri/target_state         the step ticks (agent 0 steps when TargetState k arrives);
//   datri/episode              episode start times (wall clock).
// Reference: an independent Monte Carlo of the three-stage process (std::mt19937_64, written
// here from the channel's documented semantics, not the channel library), offers and samples on
// the step grid dt = 1/30 s, the VectorEnv pre-roll (a record generated at -1 s), the same
// episode length. Compared: mean AoI after a warm-up, the delivered-packet latency mean and
// quantiles (ChannelStats in channel.json) also against the lognormal's own quantiles, the
// transmission ratio (staleness stage) and the loss rate.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "agents/core/observation.h"
#include "idl/runtime/node_support.h"
#include "idl/runtime/scenario.h"
#include "idl/bus.h"
#include "tests/integration/launch_support.h"

namespace datri::integration {
namespace {

constexpr int kDomain = 147;  // unique among the tests (integration: 141..147)
constexpr int kEpisodes = 6;
constexpr double kEpisodeS = 10.0;
constexpr double kTimeScale = 2.0;
constexpr double kWarmupS = 0.5;  // AoI samples before this (pre-roll transient) are left out

// ---- Monte Carlo of one stream (sender offers every step, receiver samples every step).
struct McResult {
  std::vector<double> aoi;          // per sampled step after the warm-up [s]
  std::vector<double> block_means;  // per 1 s block [s]
  std::vector<double> latency;      // delivered packets that replaced the held record [s]
  double offered = 0, transmitted = 0, lost = 0;
};

McResult MonteCarlo(const channel::ChannelProfile& p, double dt, int steps, int episodes,
                    std::uint64_t seed) {
  // Interval U[min, max] (floored at min_interval_s), lognormal latency with the given mean/std
  // of the delay itself, Bernoulli loss.
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> interval(p.interval.min_s, p.interval.max_s);
  const double s2 = std::log(1.0 + std::pow(p.latency.std_s / p.latency.mean_s, 2));
  std::lognormal_distribution<double> latency(std::log(p.latency.mean_s) - 0.5 * s2, std::sqrt(s2));
  std::bernoulli_distribution lose(p.loss.drop_prob);
  McResult r;
  struct InFlight {
    double arrival, gen;
  };
  for (int e = 0; e < episodes; ++e) {
    std::vector<InFlight> flight;
    double next_tx = -std::numeric_limits<double>::infinity();
    double held_gen = -std::numeric_limits<double>::infinity();
    double block_sum = 0;
    int block_n = 0;
    auto offer = [&](double now, double g) {
      r.offered += 1;
      if (now < next_tx) return;
      r.transmitted += 1;
      const double iv = std::max(p.interval.min_interval_s, interval(gen));
      next_tx += iv;
      if (!(next_tx > now)) next_tx = now + iv;
      const double l = latency(gen);
      if (lose(gen)) {
        r.lost += 1;
        return;
      }
      flight.push_back({now + l, g});
    };
    offer(-1.0, -1.0);  // pre-roll (counted as an offer, as the channel does)
    for (int k = 0; k <= steps; ++k) {
      const double t = k * dt;
      offer(t, t);
      std::sort(flight.begin(), flight.end(),
                [](const InFlight& a, const InFlight& b) { return a.arrival < b.arrival; });
      std::size_t n = 0;
      while (n < flight.size() && flight[n].arrival <= t) {
        if (flight[n].gen >= held_gen) {
          held_gen = flight[n].gen;
          if (held_gen > -0.5) r.latency.push_back(flight[n].arrival - flight[n].gen);
        }
        ++n;
      }
      flight.erase(flight.begin(), flight.begin() + static_cast<long>(n));
      if (k >= 1 && t >= kWarmupS) {
        const double a = t - held_gen;
        r.aoi.push_back(a);
        block_sum += a;
        if (++block_n == static_cast<int>(std::lround(1.0 / dt))) {
          r.block_means.push_back(block_sum / block_n);
          block_sum = 0;
          block_n = 0;
        }
      }
    }
  }
  return r;
}

// Samples of AoI in 1 s blocks (consecutive steps of one episode and one stream).
struct Blocked {
  std::vector<double> all, block_means;
  double block_sum = 0;
  int block_n = 0;
  int per_block = 30;
  void Add(double a) {
    all.push_back(a);
    block_sum += a;
    if (++block_n == per_block) {
      block_means.push_back(block_sum / block_n);
      block_sum = 0;
      block_n = 0;
    }
  }
  void Cut() { block_sum = 0, block_n = 0; }
};

struct Tick {
  std::uint32_t episode, step;
  std::int64_t recv_ns;
};
struct Release {
  std::uint32_t episode;
  std::int64_t release_ns, gen_ns;
};
struct Estimate {
  std::uint32_t episode, step;
  std::int64_t scored_ns;
  std::vector<std::int64_t> aoi_ns;
};

TEST(IntegrationAoi, AgeOfInformationMatchesTheConfiguredChannel) {
  TempDir out("datri-aoi");
  const std::vector<std::string> sets = {
      "system.output=" + out.path(),
      "system.domain_id=" + std::to_string(kDomain),
      "system.episodes=" + std::to_string(kEpisodes),
      "system.episode_s=" + std::to_string(kEpisodeS),
      "system.time_scale=" + std::to_string(kTimeScale),
      "system.network=emulated",
      "system.seed=3",
  };
  const runtime::Scenario sc = runtime::LoadScenario(DATRI_SCENARIO_FILE, sets);
  const channel::ChannelProfile& prof = sc.env.channel.inter_agent;
  ASSERT_EQ(prof.interval.model, channel::IntervalKind::kUniform);
  ASSERT_EQ(prof.latency.model, channel::LatencyKind::kLognormal);
  ASSERT_EQ(prof.loss.model, channel::LossKind::kBernoulli);
  ASSERT_DOUBLE_EQ(sc.system.curriculum_level, 1.0);  // full delays and losses
  const double dt = sc.env.dt_s, scale = sc.system.time_scale;

  bus::BusOptions bo;
  bo.backend = bus::Backend::kFastDds;
  bo.domain_id = kDomain;
  auto bus = bus::MakeBus(bo);
  auto episode_sub = bus->Subscriber<bus::Episode>(bus::kTopicEpisode);
  auto target_sub = bus->Subscriber<bus::TargetState>(bus::kTopicTargetState);
  auto estimate_sub = bus->Subscriber<bus::TargetEstimate>(bus::kTopicTargetEstimate);
  auto link_sub =
      bus->Subscriber<bus::LinkAgentState>(bus::kTopicLinkAgentState, bus::kEveryLinkPartition);
  auto transition_sub = bus->Subscriber<bus::Transition>(bus::kTopicTransition);

  std::vector<std::string> argv = {DATRI_LAUNCH_EXE, "--config", DATRI_SCENARIO_FILE, "--log-level", "warn"};
  for (const std::string& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  const std::string log = out.path() + "/launch.log";
  const int pid = StartProcess(argv, log);
  std::map<std::uint32_t, std::int64_t> start_ns;
  std::vector<Tick> ticks;
  std::vector<Release> releases;
  std::vector<Estimate> estimates;
  std::map<std::pair<std::uint32_t, std::uint32_t>, float> obs_aoi;  // (episode, step) -> AoI/scale
  // Where agent 0's observation holds its mate's AoI: the last value of the first mate block of
  // the newest frame (agents/core/observation.h).
  int aoi_index = 0;
  {
    ASSERT_TRUE(sc.env.observation.use_aoi);
    for (const agents::ObsBlock& b : agents::FrameLayout(sc.env.num_agents, sc.env.observation)) {
      aoi_index += b.dim;
      if (b.name == "mate0") break;
    }
    --aoi_index;
  }
  int rc = -1;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool done = false;
  while (!done) {
    if (std::chrono::steady_clock::now() > until) {
      StopProcess(pid);
      FAIL() << "datri-launch did not finish in 120 s:\n" << TailOfFile(log, 30);
    }
    target_sub.WaitFor(std::chrono::milliseconds(2));
    const std::int64_t now = runtime::WallNowNs();
    // Link packets first: what arrived by now is held when the tick taken now is processed.
    for (const auto& l : link_sub.Take())
      if (l.dst_id == 0 && l.src_id == 1)
        releases.push_back({l.state.episode_id, l.release_time_ns, l.state.header.gen_time_ns});
    for (const auto& t : target_sub.Take()) ticks.push_back({t.episode_id, t.step, now});
    for (const auto& tr : transition_sub.Take())
      if (tr.agent_id == 0 && static_cast<int>(tr.obs.size()) > aoi_index)
        obs_aoi[{tr.episode_id, tr.step}] = tr.obs[static_cast<std::size_t>(aoi_index)];
    for (const auto& e : estimate_sub.Take())
      estimates.push_back({e.episode_id, e.step, e.header.gen_time_ns, e.aoi_ns});
    for (const auto& e : episode_sub.Take())
      if (e.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kStart))
        start_ns[e.episode_id] = e.start_time_ns;
    done = ProcessDone(pid, &rc);
  }
  ASSERT_EQ(rc, 0) << "datri-launch failed:\n" << TailOfFile(log, 30);
  ASSERT_EQ(static_cast<int>(start_ns.size()), kEpisodes);

  // ---- Estimator AoI (TargetEstimate.aoi_ns, wall ns -> simulated s), per agent stream.
  Blocked est_aoi;
  std::vector<double> score_lag_ms;  // scoring time - the step's grid time [wall ms]
  for (int i = 0; i < sc.env.num_agents; ++i) {
    std::uint32_t last_ep = ~0u, last_step = 0;
    for (const Estimate& e : estimates) {
      if (e.episode != last_ep || e.step != last_step + 1) est_aoi.Cut();
      last_ep = e.episode, last_step = e.step;
      if (e.step * dt < kWarmupS || static_cast<int>(e.aoi_ns.size()) <= i || e.aoi_ns[i] < 0) continue;
      est_aoi.Add(e.aoi_ns[i] * 1e-9 * scale);
      if (i == 0)
        score_lag_ms.push_back(
            (e.scored_ns - (start_ns[e.episode] + static_cast<std::int64_t>(e.step * dt / scale * 1e9))) * 1e-6);
    }
  }
  // ---- Agent 0's AoI of agent 1: newest generation released to it by each step tick.
  Blocked agent_aoi;
  std::vector<double> tick_lag_ms;
  {
    std::sort(releases.begin(), releases.end(),
              [](const Release& a, const Release& b) { return a.release_ns < b.release_ns; });
    std::map<std::uint32_t, std::vector<Release>> by_ep;
    for (const Release& r : releases) by_ep[r.episode].push_back(r);
    std::uint32_t last_ep = ~0u;
    for (const Tick& t : ticks) {
      if (t.episode != last_ep) agent_aoi.Cut();
      last_ep = t.episode;
      if (t.step * dt < kWarmupS || !start_ns.count(t.episode)) continue;
      std::int64_t held = std::numeric_limits<std::int64_t>::min();
      for (const Release& r : by_ep[t.episode]) {
        if (r.release_ns > t.recv_ns) break;
        held = std::max(held, r.gen_ns);
      }
      if (held == std::numeric_limits<std::int64_t>::min()) continue;
      agent_aoi.Add((t.recv_ns - held) * 1e-9 * scale);
      tick_lag_ms.push_back(
          (t.recv_ns - (start_ns[t.episode] + static_cast<std::int64_t>(t.step * dt / scale * 1e9))) * 1e-6);
    }
  }

  // ---- Agent 0's AoI of agent 1 as the agent computed it (its observation), simulated s.
  Blocked obs_blocked;
  {
    std::pair<std::uint32_t, std::uint32_t> last{~0u, 0};
    for (const auto& [key, a] : obs_aoi) {
      if (key.first != last.first || key.second != last.second + 1) obs_blocked.Cut();
      last = key;
      // Clipped values are "no record yet" (or older than the clip): not an AoI sample.
      if (key.second * dt < kWarmupS || a >= sc.env.observation.aoi_clip) continue;
      obs_blocked.Add(a * sc.env.observation.aoi_scale_s);
    }
  }

  // ---- Monte Carlo reference at the same step rate and episode length.
  const McResult mc = MonteCarlo(prof, dt, sc.env.EpisodeSteps(), 4000, 20240613);
  const SampleStats mc_aoi = Stats(mc.aoi), mc_blocks = Stats(mc.block_means);
  const SampleStats mc_lat = Stats(mc.latency);
  const SampleStats est = Stats(est_aoi.all), est_b = Stats(est_aoi.block_means);
  const SampleStats agt = Stats(agent_aoi.all), agt_b = Stats(agent_aoi.block_means);
  const SampleStats obs = Stats(obs_blocked.all), obs_b = Stats(obs_blocked.block_means);
  const SampleStats slag = Stats(score_lag_ms), tlag = Stats(tick_lag_ms);

  // ---- Channel statistics (channel.json: the final ChannelStats of every link).
  const nlohmann::json ch = ReadJson(out.path() + "/channel.json");
  const double added_p50_ms = ch.at("added_latency_wall_ms").at("p50").get<double>();
  // Wall-clock allowance: every delivered packet crosses two DDS hops and the emulator's timer,
  // and samples are taken when a process gets the CPU; on a loaded 2-core host this adds a few
  // ms of wall time (measured: 2..5 ms), i.e. x time_scale of simulated time. kJitterWallMs is
  // that budget, fixed beforehand: no tolerance here is derived from what this run measures.
  constexpr double kJitterWallMs = 5.0;
  const double jitter_s = kJitterWallMs * 1e-3 * scale;

  std::printf("MC reference: mean AoI %.1f ms (block sd %.1f ms), delivered latency mean %.1f ms "
              "p50 %.1f p99 %.1f, tx/offer %.4f, loss %.4f\n",
              mc_aoi.mean * 1e3, std::sqrt(mc_blocks.var) * 1e3, mc_lat.mean * 1e3,
              PercentileOf(mc.latency, 50) * 1e3, PercentileOf(mc.latency, 99) * 1e3,
              mc.transmitted / mc.offered, mc.lost / mc.transmitted);
  const double s2 = std::log(1.0 + std::pow(prof.latency.std_s / prof.latency.mean_s, 2));
  const double mu = std::log(prof.latency.mean_s) - 0.5 * s2;
  const double ln_p50 = std::exp(mu), ln_p99 = std::exp(mu + 2.3263478740408408 * std::sqrt(s2));
  std::printf("lognormal itself: mean %.1f ms p50 %.1f ms p99 %.1f ms\n", prof.latency.mean_s * 1e3,
              ln_p50 * 1e3, ln_p99 * 1e3);
  std::printf("timing: estimator scores %.2f ms (sd %.2f) after the grid, agent ticks %.2f ms "
              "(sd %.2f), channel added latency p50 %.2f ms p99 %.2f ms (wall)\n",
              slag.mean, std::sqrt(slag.var), tlag.mean, std::sqrt(tlag.var), added_p50_ms,
              ch.at("added_latency_wall_ms").at("p99").get<double>());

  // Mean AoI: SE from 1 s block means (AoI is correlated over ~0.2 s).
  auto check_aoi = [&](const char* who, const SampleStats& all, const SampleStats& blocks) {
    const double se = std::sqrt(blocks.var / std::max(blocks.n, 1) + mc_blocks.var / mc_blocks.n);
    const double tol = 4.0 * se + jitter_s;
    const double diff = all.mean - mc_aoi.mean;
    std::printf("%-22s mean AoI %.1f ms (n %d, %d blocks) vs MC %.1f ms: diff %+.1f ms, tol %.1f ms "
                "(4 se %.1f + jitter %.1f)\n",
                who, all.mean * 1e3, all.n, blocks.n, mc_aoi.mean * 1e3, diff * 1e3, tol * 1e3,
                4 * se * 1e3, jitter_s * 1e3);
    EXPECT_GE(blocks.n, 20) << who;
    // The pipeline can only add delay: allow the jitter on the high side only.
    EXPECT_LT(diff, tol) << who;
    EXPECT_GT(diff, -4.0 * se - 0.25 * jitter_s) << who;
  };
  check_aoi("estimator (aoi_ns)", est, est_b);
  check_aoi("agent 0 <- agent 1", agt, agt_b);
  check_aoi("agent 0's observation", obs, obs_b);

  // Latency of delivered packets, per link, against the MC of the delivered packets (what the
  // channel records: the held record's release time minus its generation time).
  for (const auto& l : ch.at("links")) {
    const double n = l.at("delivered").get<double>();
    const double mean = l.at("latency_mean_ms").get<double>() * 1e-3;
    const double p50 = l.at("latency_p50_ms").get<double>() * 1e-3;
    const double p99 = l.at("latency_p99_ms").get<double>() * 1e-3;
    const double se_mean = std::sqrt(mc_lat.var / n);
    // Quantile standard errors: sqrt(p (1 - p) / n) / density, density from the MC sample.
    auto q_se = [&](double pct) {
      const double q = PercentileOf(mc.latency, pct);
      const double h = 0.005;
      const double cnt = std::count_if(mc.latency.begin(), mc.latency.end(),
                                       [&](double x) { return std::abs(x - q) < h; });
      const double dens = cnt / (2 * h * mc.latency.size());
      return std::sqrt(pct / 100 * (1 - pct / 100) / n) / dens;
    };
    const double mc_p50 = PercentileOf(mc.latency, 50), mc_p99 = PercentileOf(mc.latency, 99);
    const double tol_mean = 4 * se_mean + jitter_s, tol_p50 = 4 * q_se(50) + jitter_s;
    const double tol_p99 = 4 * q_se(99) + 3 * jitter_s;  // the tail takes the scheduling spikes
    std::printf("link %u->%u: n %.0f, latency mean %.1f (MC %.1f, tol +%.1f) p50 %.1f (MC %.1f, "
                "tol +%.1f; lognormal %.1f) p99 %.1f (MC %.1f, tol +%.1f; lognormal %.1f) ms; "
                "tx/offer %.4f, loss %.4f\n",
                l.at("src").get<unsigned>(), l.at("dst").get<unsigned>(), n, mean * 1e3,
                mc_lat.mean * 1e3, tol_mean * 1e3, p50 * 1e3, mc_p50 * 1e3, tol_p50 * 1e3,
                ln_p50 * 1e3, p99 * 1e3, mc_p99 * 1e3, tol_p99 * 1e3, ln_p99 * 1e3,
                l.at("sent").get<double>() / l.at("offered").get<double>(),
                l.at("dropped_loss").get<double>() / l.at("sent").get<double>());
    EXPECT_GT(n, 300);
    EXPECT_LT(mean - mc_lat.mean, tol_mean);
    EXPECT_GT(mean - mc_lat.mean, -4 * se_mean);
    EXPECT_LT(p50 - mc_p50, tol_p50);
    EXPECT_GT(p50 - mc_p50, -4 * q_se(50));
    EXPECT_LT(p99 - mc_p99, tol_p99);
    EXPECT_GT(p99 - mc_p99, -4 * q_se(99));
    // The delivered latencies come from the configured lognormal: its median is between the
    // delivered median and the delivered median + 10 ms (out-of-order discards remove the
    // slow packets, lowering the delivered quantiles slightly).
    EXPECT_GT(ln_p50, mc_p50);
    EXPECT_LT(ln_p50, mc_p50 + 0.01);
    // Staleness and loss stages: transmissions per offer and losses per transmission.
    const double sent = l.at("sent").get<double>(), offered = l.at("offered").get<double>();
    const double tx = mc.transmitted / mc.offered;
    EXPECT_NEAR(sent / offered, tx, 4 * std::sqrt(tx * (1 - tx) / offered) + 0.01);
    const double loss = l.at("dropped_loss").get<double>() / sent;
    EXPECT_NEAR(loss, prof.loss.drop_prob,
                4 * std::sqrt(prof.loss.drop_prob * (1 - prof.loss.drop_prob) / sent));
  }
}

}  // namespace
}  // namespace datri::integration
