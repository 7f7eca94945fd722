// datri-train: trains the shared MAPPO policy on the vectorized environment under a step and/or
// wall-clock budget, with the paper's curriculum, checkpoints, training curves (CSV) and the
// exported policy file. A run needs a budget, or --forever to train until Ctrl-C (which, like
// SIGTERM, ends the run after the update under way and saves the checkpoint and the policy).
// `--benchmark` measures training throughput instead (no files written).
#include "agents/core/base/cli.h"
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <string>
#include <vector>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_config.h"
#include "agents/core/base/yaml_override.h"
#include "agents/core/observation.h"
#include "agents/core/policy_file.h"
#include "trainer/core/env/vec_env.h"
#include "trainer/core/torch_runtime.h"
#include "trainer/core/trainer.h"
#include "trainer/tools/train_run.h"

namespace {

using namespace datri::trainer;
namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

struct Args {
  std::string config;
  std::string out = "runs/train";
  std::string resume;
  std::string init_policy;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  int envs = -1;
  int threads = -1;
  int torch_threads = -1;
  std::int64_t steps = -1;
  double wall_s = -1.0;
  int checkpoint_every = -1;
  int snapshot_every = 0;
  long long seed = -1;
  bool forever = false;
  bool quiet = false;
  bool print_config = false;
  double curriculum_fit = -1.0;
  // benchmark
  bool benchmark = false;
  std::vector<int> bench_envs;
  int bench_updates = 3;
};

std::string Human(double x) {
  char buf[32];
  if (x >= 1e9) std::snprintf(buf, sizeof(buf), "%.2fG", x / 1e9);
  else if (x >= 1e6) std::snprintf(buf, sizeof(buf), "%.2fM", x / 1e6);
  else if (x >= 1e3) std::snprintf(buf, sizeof(buf), "%.1fk", x / 1e3);
  else std::snprintf(buf, sizeof(buf), "%.0f", x);
  return buf;
}

std::string Duration(double s) {
  if (!(s >= 0) || s > 1e7) return "--";
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  return buf;
}

double MeanLevel(const datri::world::CurriculumLevels& l) {
  double s = 0;
  for (double v : l) s += v;
  return s / datri::world::kNumCurriculumDims;
}

// train.yaml: the resolved run file (every field, as trained; datri-train --config reads it
// back), headed by the file and the assignments it came from.
std::string RunFileText(const std::string& config, const std::vector<std::string>& sets,
                        const TrainFile& tf) {
  std::string text = "# " + datri::BuildInfoText() + "\n# " +
                     (config.empty() ? std::string("(defaults)") : config);
  for (const std::string& o : sets) text += " --set " + o;
  return text + "\n" + TrainFileToYaml(tf);
}

// The budget and bookkeeping flags as assignments to the run file, after the --set ones, so the
// run file is read and validated once with everything applied.
std::vector<std::string> Assignments(const Args& a) {
  std::vector<std::string> sets = a.overrides;
  auto set = [&](const char* key, auto value) { sets.push_back(fmt::format("{}={}", key, value)); };
  if (a.envs > 0) set("run.envs", a.envs);
  if (a.threads >= 0) set("run.env_threads", a.threads);
  if (a.torch_threads > 0) set("trainer.num_threads", a.torch_threads);
  if (a.steps >= 0) set("run.steps", a.steps);
  if (a.wall_s >= 0) set("run.wall_s", a.wall_s);
  if (a.forever) {
    set("run.steps", 0);
    set("run.wall_s", 0);
  }
  if (a.checkpoint_every >= 0) set("run.checkpoint_every", a.checkpoint_every);
  if (a.seed >= 0) set("trainer.seed", a.seed);
  return sets;
}

// --curriculum-fit: env.curriculum.step_scale such that the last ramp ends at `fit` of the step
// budget (both known only once the run file is read).
double FittedStepScale(const TrainFile& tf, double fit) {
  if (tf.run.steps <= 0) throw datri::ConfigError("--curriculum-fit", "needs a --steps budget");
  double last_end = 0;
  for (const datri::world::Ramp& r : tf.env.curriculum.ramps)
    last_end = std::max(last_end, r.end_step);
  return fit * tf.run.steps / std::max(last_end, 1.0);
}

// Throughput benchmark: `updates` timed updates (after one warm-up update) per number of worlds.
// The actor's and the critic's optimisation are timed on their own threads: with
// trainer.concurrent_critic they overlap, and the PPO update takes about the longer of the two.
int Benchmark(const TrainFile& tf, const Args& a) {
  std::printf("| worlds | env threads | torch threads | concurrent critic | rollout x T | "
              "world steps/s | env step %% | actor+critic fwd %% | PPO update %% | actor opt. %% | "
              "critic opt. %% | s/update |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int n : a.bench_envs) {
    VectorEnv venv(tf.env, n, tf.run.env_threads);
    venv.SetTracking(false);  // as in training
    TimedEnv env(venv);
    Trainer trainer(tf.trainer, env);
    trainer.RunUpdate();  // warm-up (allocations, first-touch)
    env.TakeStepSeconds();
    double total = 0, rollout = 0, step = 0, critic = 0, actor = 0;
    std::int64_t steps = 0;
    for (int u = 0; u < a.bench_updates; ++u) {
      const UpdateStats s = trainer.RunUpdate();
      total += s.seconds;
      rollout += s.rollout_seconds;
      critic += s.critic_seconds;
      actor += s.actor_seconds;
      step += env.TakeStepSeconds();
      steps += static_cast<std::int64_t>(tf.trainer.rollout_length) * n;
    }
    std::printf("| %d | %d | %d | %s | %d | %.0f | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f |\n", n,
                venv.threads(), tf.trainer.num_threads, tf.trainer.concurrent_critic ? "yes" : "no",
                tf.trainer.rollout_length, steps / total, 100 * step / total,
                100 * (rollout - step) / total, 100 * (total - rollout) / total,
                100 * actor / total, 100 * critic / total, total / a.bench_updates);
    std::fflush(stdout);
  }
  return 0;
}

int Train(const TrainFile& tf, const Args& a, const std::string& config_text,
          const std::string& command) {
  fs::create_directories(a.out);
  std::ofstream((fs::path(a.out) / "command.txt").string(), std::ios::app)
      << command << "  # " << datri::BuildInfoText() << "\n";
  const std::string ckpt = (fs::path(a.out) / "checkpoint.pt").string();
  const std::string policy_path = (fs::path(a.out) / "final.policy").string();
  const std::string env_yaml = (fs::path(a.out) / "env.yaml").string();
  const std::string curve_path = (fs::path(a.out) / "curves.csv").string();
  std::ofstream((fs::path(a.out) / "train.yaml").string()) << config_text;
  std::ofstream(env_yaml) << "# " << datri::BuildInfoText() << "\n" << datri::ToYamlText(tf.env);

  VectorEnv venv(tf.env, tf.run.envs, tf.run.env_threads);
  venv.SetTracking(false);  // training reads neither the target track nor its metrics
  TimedEnv env(venv);
  Trainer trainer(tf.trainer, env);
  const int N = tf.run.envs;
  bool append = false;
  if (!a.resume.empty()) {
    if (!trainer.LoadCheckpoint(a.resume))
      spdlog::warn("{} holds no world state of this env (other build or config): the worlds "
                   "start fresh episodes; the learner continues exactly", a.resume);
    append = fs::exists(curve_path);
    spdlog::info("resumed from {} at update {}, global step {}", a.resume, trainer.num_updates(),
                 trainer.global_step() / N);
  } else if (!a.init_policy.empty()) {
    const datri::agents::PolicyFile file = datri::agents::ReadPolicyFile(a.init_policy);
    trainer.LoadActor(file);
    // Allowed on purpose (a policy can be fine-tuned into a new meaning of a block, such as the
    // monocular fallback), but said: what it was trained on is not what it will see.
    const std::string mismatch = datri::agents::PolicyLayoutMismatch(
        file.obs_layout, datri::agents::ObservationLayout(venv.num_agents(), tf.env.observation));
    if (!mismatch.empty())
      spdlog::warn("--init-policy {}: {}; the exported policy records this configuration's layout",
                   a.init_policy, mismatch);
    const int warmup = tf.trainer.critic_warmup_updates;
    spdlog::info("actor and observation statistics from {} (version {}); a fresh critic{}",
                 a.init_policy, trainer.num_updates(),
                 warmup > 0 ? fmt::format(", fitted alone for {} updates", warmup) : std::string());
    if (warmup == 0)
      spdlog::warn("--init-policy without trainer.critic_warmup_updates: the first actor steps "
                   "use a fresh critic's advantages");
  }
  std::ofstream curve(curve_path, append ? std::ios::app : std::ios::trunc);
  if (!curve) throw std::runtime_error("cannot write " + curve_path);
  if (!append) WriteCurveHeader(curve);

  spdlog::info("datri-train: {} worlds x {} agents, obs {} state {}, {} env threads, {} torch "
               "threads; {}", N, venv.num_agents(), venv.obs_dim(), venv.state_dim(),
               venv.threads(), tf.trainer.num_threads, datri::world::SummarizeEnvConfig(tf.env));
  spdlog::info("budget: {} global steps, {} s wall; output {}",
               tf.run.steps > 0 ? std::to_string(tf.run.steps) : std::string("unbounded"),
               tf.run.wall_s > 0 ? fmt::format("{:.0f}", tf.run.wall_s) : std::string("unbounded"),
               a.out);
  if (tf.run.steps <= 0 && tf.run.wall_s <= 0)
    spdlog::info("no budget (--forever): training runs until Ctrl-C or SIGTERM, which end it "
                 "after the update under way and save the checkpoint and the policy");

  const bool tty = !a.quiet && isatty(fileno(stderr));
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t start_step = trainer.global_step() / N;
  double last_update_s = 0.0;
  std::string last_reason = "interrupted";
  double ret_ema = 0, valid_ema = 0;
  bool have_ema = false;
  while (true) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::int64_t gstep = trainer.global_step() / N;
    if (g_stop) { last_reason = "interrupted"; break; }
    if (tf.run.steps > 0 && gstep >= tf.run.steps) { last_reason = "step budget reached"; break; }
    if (tf.run.wall_s > 0 && elapsed + last_update_s > tf.run.wall_s) {
      last_reason = "wall budget reached";
      break;
    }
    const UpdateStats s = trainer.RunUpdate();
    const double env_s = env.TakeStepSeconds();
    last_update_s = s.seconds;
    CurveRow r;
    r.update = s.update;
    r.global_step = s.global_step / N;
    r.env_steps = s.global_step;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.mean_reward = s.mean_reward;
    r.episodes = s.episodes;
    r.episode_return = s.episode_return;
    r.valid_rate = s.valid_triangulation_rate;
    r.episode_length = s.episode_length;
    r.policy_loss = s.policy_loss;
    r.value_loss = s.value_loss;
    r.entropy = s.entropy;
    r.approx_kl = s.approx_kl;
    r.clip_fraction = s.clip_fraction;
    r.expert_loss = s.expert_loss;
    r.actor_lr = s.actor_lr;
    r.fps = s.fps;
    r.env_step_s = env_s;
    r.rollout_s = s.rollout_seconds;
    r.update_s = s.seconds - s.rollout_seconds;
    const datri::world::CurriculumLevels& lv = venv.levels();
    for (int d = 0; d < datri::world::kNumCurriculumDims; ++d) r.levels[d] = lv[d];
    WriteCurveRow(curve, r);
    curve.flush();
    if (s.episodes > 0) {
      if (!have_ema) { ret_ema = s.episode_return; valid_ema = s.valid_triangulation_rate; }
      ret_ema = 0.7 * ret_ema + 0.3 * s.episode_return;
      valid_ema = 0.7 * valid_ema + 0.3 * s.valid_triangulation_rate;
      have_ema = true;
    }
    // ETA: whichever budget ends first.
    const double rate = (r.global_step - start_step) / std::max(r.wall_s, 1e-9);
    double eta = 1e30;
    if (tf.run.steps > 0) eta = std::min(eta, (tf.run.steps - r.global_step) / std::max(rate, 1e-9));
    if (tf.run.wall_s > 0) eta = std::min(eta, tf.run.wall_s - r.wall_s);
    if (!s.imitation && trainer.num_updates() == tf.trainer.imitation_updates + 1 &&
        tf.trainer.imitation_updates > 0) {
      if (tty) std::fprintf(stderr, "\n");
      spdlog::info("imitation warm start done after {} updates; PPO from here",
                   tf.trainer.imitation_updates);
    }
    const std::string phase =
        s.imitation ? fmt::format("imitation (bc loss {:.4f}) | ", s.policy_loss) : std::string();
    char line[360];
    std::snprintf(line, sizeof(line),
                  "%supd %lld | step %s%s%s | %s env-steps | %s fps | ETA %s | return %.2f | valid "
                  "%.1f%% | len %.0f | kl %.4f | level %.2f",
                  phase.c_str(), static_cast<long long>(r.update), Human(r.global_step).c_str(),
                  tf.run.steps > 0 ? "/" : "",
                  tf.run.steps > 0 ? Human(tf.run.steps).c_str() : "",
                  Human(r.env_steps).c_str(), Human(s.fps).c_str(), Duration(eta).c_str(),
                  have_ema ? ret_ema : 0.0, 100 * (have_ema ? valid_ema : 0.0), s.episode_length,
                  s.approx_kl, MeanLevel(lv));
    if (tty) std::fprintf(stderr, "\r\033[K%s", line);
    else spdlog::info("{}", line);
    if (tf.run.checkpoint_every > 0 && s.update % tf.run.checkpoint_every == 0)
      trainer.SaveCheckpoint(ckpt);
    if (a.snapshot_every > 0 && s.update % a.snapshot_every == 0) {
      fs::create_directories(fs::path(a.out) / "snapshots");
      trainer.ExportPolicy(
          (fs::path(a.out) / "snapshots" / fmt::format("update_{:06d}.policy", s.update)).string());
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A run stopped before its budget is not finished: its policy is interrupted.policy, and
  // final.policy (what scripts look for) appears only once the budget is spent (or a --forever
  // run is stopped, its normal end).
  const bool finished = a.forever || last_reason != "interrupted";
  const std::string out_policy =
      finished ? policy_path : (fs::path(a.out) / "interrupted.policy").string();
  trainer.SaveCheckpoint(ckpt);
  trainer.ExportPolicy(out_policy);
  const std::int64_t gstep = trainer.global_step() / N;
  spdlog::info("stopped ({}): {} updates, {} global steps, {} env steps, {:.1f} s wall",
               last_reason, trainer.num_updates(), gstep, trainer.global_step(), wall);
  spdlog::info("checkpoint {}, curves {}, policy {}", ckpt, curve_path, out_policy);
  if (!finished) {
    spdlog::warn("the budget was not spent: continue with --resume {}", ckpt);
    return 130;
  }
  std::printf("evaluate with:\n  datri-eval --config %s --policy %s --episodes 1000 --json %s\n",
              env_yaml.c_str(), policy_path.c_str(),
              (fs::path(a.out) / "eval.json").string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // OpenBLAS must not run a thread pool of its own beside torch's. It reads this variable when
  // it is loaded, which for libtorch's BLAS is before main(); the Trainer sets that one directly
  // (UseSingleThreadedBlas), this covers a BLAS loaded later.
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  KeepFreedTensorMemory();  // before any thread exists, so that every thread shares the arena
  CLI::App app{"datri-train: MAPPO training of the shared datri policy on the vectorized "
               "environment (curriculum, checkpoints, training curves, policy export)"};
  Args a;
  app.add_option("-c,--config", a.config,
                 "run YAML with sections env: (datri::world::EnvConfig), trainer: (TrainConfig), run: (budget)")
      ->check(CLI::ExistingFile);
  app.add_option("-o,--out", a.out, "run directory (checkpoint.pt, curves.csv, final.policy, "
                                    "env.yaml, train.yaml)")->capture_default_str();
  app.add_option("--set", a.overrides,
                 "override one field of the run file, KEY=VALUE with a dotted key, its section "
                 "(env, trainer, run) optional where only one section has the field: "
                 "spawn.max_pointing_error_deg=90 is env.spawn.max_pointing_error_deg=90 "
                 "(repeatable; the value is YAML; train.yaml in the run directory records the "
                 "result)");
  app.add_option("--resume", a.resume, "continue from this checkpoint (same config)")
      ->check(CLI::ExistingFile);
  app.add_option("--init-policy", a.init_policy,
                 "start the actor (and observation statistics) from this policy file, with a "
                 "fresh critic and optimiser at global step 0: fine-tuning a trained policy. The "
                 "curriculum restarts too, so pin it (--set env.curriculum.pinned_level=1), and "
                 "fit the critic first (--set trainer.critic_warmup_updates=N)")
      ->check(CLI::ExistingFile)->excludes("--resume");
  app.add_option("--envs", a.envs, "parallel worlds (default: run.envs, 1024)")
      ->check(CLI::Range(1, 65536));
  app.add_option("--threads", a.threads, "threads stepping the worlds (0: one per core; default "
                                         "run.env_threads)")->check(CLI::Range(0, 256));
  app.add_option("--torch-threads", a.torch_threads, "torch threads (default trainer.num_threads)")
      ->check(CLI::Range(1, 256));
  app.add_option("--steps", a.steps, "budget in global steps (one Step of every world); 0: none")
      ->check(CLI::Range(static_cast<std::int64_t>(0), static_cast<std::int64_t>(1e12)));
  app.add_option("--wall", a.wall_s, "budget in wall-clock seconds; 0: none")
      ->check(CLI::Range(0.0, 1e8));
  app.add_option("--checkpoint-every", a.checkpoint_every, "updates between checkpoints (0: final "
                                                           "only; default run.checkpoint_every)")
      ->check(CLI::Range(0, 1'000'000));
  app.add_option("--snapshot-every", a.snapshot_every,
                 "also export the policy every this many updates to <out>/snapshots/"
                 "update_NNNNNN.policy (0: none), to pick a policy by datri-eval's metrics, which "
                 "the training return does not track")->check(CLI::Range(0, 1'000'000));
  app.add_option("--seed", a.seed, "seed (default trainer.seed)")
      ->check(CLI::Range(0LL, 1LL << 62));
  app.add_option("--curriculum-fit", a.curriculum_fit,
                 "set env.curriculum.step_scale so the last ramp ends at this fraction of the "
                 "--steps budget (needs a step budget)")->check(CLI::Range(0.01, 1.0));
  app.add_flag("--forever", a.forever,
               "no budget: train until Ctrl-C or SIGTERM, which end the run after the update "
               "under way and save checkpoint.pt and final.policy")
      ->excludes("--steps")
      ->excludes("--wall");
  app.add_flag("-q,--quiet", a.quiet, "no updating progress line: progress as log lines");
  app.add_flag("--print-config", a.print_config,
               "print the whole run file (defaults, --config, --set and the budget flags "
               "applied) as YAML that --config reads back, and exit");
  app.add_flag("--benchmark", a.benchmark, "measure training throughput and its breakdown");
  app.add_option("--bench-envs", a.bench_envs, "worlds per benchmark case")->delimiter(',')
      ->check(CLI::Range(1, 65536));
  app.add_option("--bench-updates", a.bench_updates, "timed updates per case")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  DATRI_PARSE_COMMAND_LINE(app, argc, argv);
  // Logs on stderr, data (tables, JSON, the configuration) on stdout: `> file` keeps only data.
  spdlog::set_default_logger(spdlog::stderr_color_mt("datri-train"));

  try {
    YAML::Node root = a.config.empty() ? YAML::Node() : datri::ReadYamlFile(a.config);
    std::vector<std::string> sets = Assignments(a);
    datri::ApplyYamlOverrides(root, sets, datri::SectionsOf<TrainFile>());
    TrainFile tf = LoadTrainFile(root);
    if (a.curriculum_fit > 0) {
      sets.push_back(fmt::format("env.curriculum.step_scale={}",
                                 FittedStepScale(tf, a.curriculum_fit)));
      datri::ApplyYamlOverrides(root, {sets.back()});
      tf = LoadTrainFile(root);
      spdlog::info("curriculum: step_scale {:.5g} (last ramp ends at global step {:.0f})",
                   tf.env.curriculum.step_scale, a.curriculum_fit * tf.run.steps);
    }
    if (a.print_config) {
      std::printf("%s", TrainFileToYaml(tf).c_str());
      return 0;
    }
    if (a.benchmark) {
      if (a.bench_envs.empty()) a.bench_envs = {1024, 4096};
      return Benchmark(tf, a);
    }
    if (tf.run.steps <= 0 && tf.run.wall_s <= 0 && !a.forever) {
      std::fprintf(stderr, "datri-train: error: no budget: give --steps N (global steps) or --wall "
                           "SECONDS, or run.steps / run.wall_s in the --config file; --forever "
                           "trains until Ctrl-C (which saves the checkpoint and the policy)\n");
      return datri::kUsageErrorExit;
    }
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    std::string command;
    for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
    return Train(tf, a, RunFileText(a.config, sets, tf), command);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "datri-train: error: %s\n", e.what());
    return 1;
  }
}
