// datri-eval: evaluates a policy (the scripted baseline or a policy file) on the vectorized
// environment at pinned full curriculum difficulty and prints the paper's Table II columns.
#include "agents/core/base/cli.h"
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <optional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <string>
#include <vector>

#include "agents/core/base/progress.h"
#include "agents/core/base/build_info.h"
#include "agents/core/base/yaml_config.h"
#include "agents/core/base/yaml_override.h"
#include "agents/world/env_config.h"
#include "agents/world/trace.h"
#include "trainer/core/env/evaluate.h"
#include "trainer/core/env/vec_env.h"
#include "trainer/tools/eval_report.h"

namespace {

using namespace datri::trainer;

struct Args {
  std::string config;
  std::vector<std::string> overrides;  // --set KEY=VALUE on the env config
  std::string policy = "scripted";
  std::string name;
  int episodes = 200;
  int envs = 64;
  int threads = 0;
  std::uint64_t seed = 1;
  double level = 1.0;
  std::string json_out, markdown_out, sweep, sweep_csv = "sweep.csv", trace_csv, timeseries_csv;
  int sweep_points = 11;
  int trace_episodes = 1;
  bool quiet = false;
  std::vector<std::string> table;
  bool no_paper = false;
  bool print_config = false;
};

// The paper's Table II, keyed by the condition names of trainer/configs/*.yaml.
struct PaperRow {
  const char* key;
  const char* label;
  double rmse, rmse_std, valid, vis, conv, coll, loss;
};
constexpr PaperRow kPaper[] = {
    {"noisy", "noisy (perception-consistent) reward", 0.547, 0.217, 78.1, 84.1, 75.3, 0.155, 6.1},
    {"clean", "clean (privileged) reward", 0.633, -1, 79.1, 86.7, 51.9, 0.251, 8.3},
    {"no_aoi", "no AoI", 0.701, -1, 68.5, 83.2, 52.0, 0.269, 8.9},
    {"angular_only", "angular-only covariance", 1.546, -1, 32.2, 54.9, 89.1, 0.193, 17.3},
    {"mlp_stacked", "MLP, stacked observations", 1.561, -1, 0.7, 2.2, 5.0, 0.260, 0.9},
};

const PaperRow* FindPaper(const std::string& method) {
  for (const auto& p : kPaper)
    if (method == p.key) return &p;
  return nullptr;
}

std::string F(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

// Combines rows written by --json into one comparison table (Markdown and JSON), each of the
// five conditions followed by the paper's figures.
int WriteComparison(const Args& a) {
  nlohmann::json out = nlohmann::json::array();
  std::string md =
      "| Method | N | RMSE (m) | Tri Valid (%) | Visibility (%) | Conv. (steps) | Coll. (%) | "
      "Track Loss |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& file : a.table) {
    std::ifstream f(file);
    if (!f) throw std::runtime_error("cannot read " + file);
    nlohmann::json j;
    try {
      f >> j;
    } catch (const std::exception& e) {
      throw std::runtime_error(file + ": not a datri-eval --json file: " + e.what());
    }
    // Rows written before the one summary schema name the episode count "N".
    if (!j.contains("episodes") && j.contains("N")) j["episodes"] = j["N"];
    for (const char* k : {"method", "episodes", "rmse_m", "tri_valid_pct", "visibility_pct",
                          "convergence_steps", "collisions_pct", "track_loss"})
      if (!j.contains(k)) throw std::runtime_error(file + ": missing field '" + k + "'");
    const std::string method = j["method"].get<std::string>();
    auto mean = [&](const char* k) { return j[k]["mean"].get<double>(); };
    md += "| " + method + " | " + std::to_string(j["episodes"].get<int>()) + " | " +
          RmseCell(mean("rmse_m"), j["rmse_m"]["std"].get<double>(),
                   j["rmse_m"].value("n", 1)) +
          " | " + F("%.1f", mean("tri_valid_pct")) + " | " + F("%.1f", mean("visibility_pct")) +
          " | " + F("%.1f", mean("convergence_steps")) + " | " +
          F("%.3f", mean("collisions_pct")) + " | " + F("%.1f", mean("track_loss")) + " |\n";
    nlohmann::json row = {{"method", method}, {"source", file}, {"ours", j}};
    if (const PaperRow* p = a.no_paper ? nullptr : FindPaper(method)) {
      md += std::string("| *paper: ") + p->label + "* | >4000 | " + F("%.3f", p->rmse) +
            (p->rmse_std >= 0 ? " ± " + F("%.3f", p->rmse_std) : std::string()) + " | " +
            F("%.1f", p->valid) + " | " + F("%.1f", p->vis) + " | " + F("%.1f", p->conv) +
            " | " + F("%.3f", p->coll) + " | " + F("%.1f", p->loss) + " |\n";
      row["paper"] = {{"rmse_m", p->rmse},        {"tri_valid_pct", p->valid},
                      {"visibility_pct", p->vis}, {"convergence_steps", p->conv},
                      {"collisions_pct", p->coll}, {"track_loss", p->loss}};
      if (p->rmse_std >= 0) row["paper"]["rmse_std_m"] = p->rmse_std;
    }
    out.push_back(row);
  }
  std::printf("%s", md.c_str());
  if (!a.markdown_out.empty()) {
    std::ofstream f(a.markdown_out);
    if (!f) throw std::runtime_error("cannot write " + a.markdown_out);
    f << md;
  }
  if (!a.json_out.empty()) {
    std::ofstream f(a.json_out);
    if (!f) throw std::runtime_error("cannot write " + a.json_out);
    f << out.dump(2) << "\n";
  }
  return 0;
}

EvalResult RunOnce(const datri::world::EnvConfig& cfg, const Args& a, bool tty, const EvalOptions* extra) {
  VectorEnv env(cfg, std::min(a.envs, a.episodes), a.threads);
  auto policy = MakeEvalPolicy(a.policy, env);
  EvalOptions opt = extra ? *extra : EvalOptions{};
  opt.episodes = a.episodes;
  opt.seed = a.seed;
  std::optional<datri::ProgressLine> progress;
  if (!a.quiet) {
    progress.emplace("episodes", a.episodes, datri::ProgressLine::Options{.tty = tty});
    opt.progress = [&progress](double done, int) { progress->Update(done); };
  }
  EvalResult r = Evaluate(env, *policy, opt);
  if (progress) progress->Finish();
  return r;
}

void WriteSweep(const datri::world::EnvConfig& base, const Args& a, bool tty) {
  std::ofstream csv(a.sweep_csv);
  if (!csv) throw std::runtime_error("cannot write " + a.sweep_csv);
  const bool delay = a.sweep == "delay";
  csv << (delay ? "latency_mean_ms" : "target_speed_mps")
      << ",N,rmse_m,rmse_std_m,sqrt_trace_m,tri_valid_pct,visibility_pct,convergence_steps,"
         "collisions_pct,track_loss,tri_valid_ceiling_pct,track_rmse_m,track_rmse_tri_m,"
         "track_valid_pct,track_nees_mean\n";
  for (int k = 0; k < a.sweep_points; ++k) {
    const double frac = a.sweep_points > 1 ? double(k) / (a.sweep_points - 1) : 0.0;
    datri::world::EnvConfig cfg = base;
    double value;
    if (delay) {
      // Mean inter-agent latency 0..500 ms; the spread keeps the default's coefficient of
      // variation (30 ms at 100 ms) in the configured latency model.
      value = 500.0 * frac;
      auto& lat = cfg.channel.inter_agent.latency;
      const double mean_s = std::max(value / 1000.0, 1e-4);
      lat.mean_s = mean_s;
      lat.std_s = 0.3 * mean_s;
      lat.value_s = mean_s;
    } else {
      value = 12.0 * frac;
      cfg.target.speed = value;
    }
    Validate(cfg);
    if (!a.quiet) std::fprintf(stderr, "%s = %.1f\n", delay ? "latency_ms" : "speed_mps", value);
    const TableRow r = MakeRow(a.policy, RunOnce(cfg, a, tty, nullptr));
    const auto& m = r.metrics;
    csv << value << "," << r.n << "," << m.rmse_m.mean << "," << m.rmse_m.std << ","
        << r.mean_sqrt_trace_m << "," << m.tri_valid_pct.mean << "," << m.visibility_pct.mean
        << "," << m.convergence_steps.mean << "," << m.collisions_pct.mean << ","
        << m.track_loss.mean << "," << r.valid_ceiling_pct.mean << "," << m.track_rmse_m.mean
        << "," << m.track_rmse_tri_m.mean << "," << m.track_valid_pct.mean << ","
        << m.track_nees_mean.mean << "\n";
  }
  std::printf("wrote %s\n", a.sweep_csv.c_str());
}

// The env config: a datri::world::EnvConfig file, or a datri-train run file or a scenario (its
// env: section), with the --set overrides applied to it. Their keys name EnvConfig fields, with
// or without the "env." of a run file, so the same --set serves datri-train and datri-eval.
datri::world::EnvConfig LoadEvalEnv(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root = file.empty() ? YAML::Node() : datri::ReadYamlFile(file);
  const bool run_file =
      root.IsMap() && root["env"] &&
      (root["trainer"] || root["run"] || root["system"] || root.size() == 1);
  YAML::Node env = run_file ? root["env"] : root;
  // --set keys are qualified as in every tool (QualifyAssignment) with env as the only section,
  // then applied inside it.
  const datri::ConfigSections sections = {{"env", datri::FieldNames<datri::world::EnvConfig>()}};
  for (const std::string& o : overrides) {
    datri::YamlAssignment s = datri::ParseYamlAssignment(o);
    datri::QualifyAssignment(s, sections);
    s.keys.erase(s.keys.begin());
    datri::ApplyYamlAssignment(env, s);
  }
  return datri::world::LoadEnvConfig(env, run_file ? "env" : "");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"datri-eval: evaluate a policy on the vectorized environment at full difficulty "
               "and print the paper's Table II columns"};
  Args a;
  app.add_option("-c,--config", a.config, "environment YAML (datri::world::EnvConfig, or a datri-train run file or a "
                             "datri-launch scenario whose env: section is used; default: built-in "
                             "defaults)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", a.overrides,
                 "override one env field, KEY=VALUE with a dotted key, with or without the "
                 "leading env. (spawn.max_pointing_error_deg=90 is env.spawn.max_pointing_error_deg=90); "
                 "repeatable, the value is YAML");
  app.add_option("--policy", a.policy, "'scripted' or a policy file")
      ->check(CLI::IsMember({"scripted"}) | CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--name", a.name, "method name in the table (default: the policy)");
  app.add_option("-e,--episodes", a.episodes, "episodes to evaluate")
      ->check(CLI::Range(1, 10'000'000))->capture_default_str();
  app.add_option("--envs", a.envs, "parallel worlds")->check(CLI::Range(1, 65536))
      ->capture_default_str();
  app.add_option("--threads", a.threads, "threads (0: all cores)")->check(CLI::Range(0, 256))
      ->capture_default_str();
  app.add_option("--seed", a.seed, "seed")->capture_default_str();
  app.add_option("--level", a.level, "pinned curriculum level")->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--json", a.json_out, "write the row as JSON to this file");
  app.add_option("--markdown", a.markdown_out, "write the Markdown table to this file");
  app.add_option("--sweep", a.sweep, "robustness envelope: delay (0-500 ms) or speed (0-12 m/s)")
      ->check(CLI::IsMember({"delay", "speed"}));
  app.add_option("--sweep-csv", a.sweep_csv, "CSV file of the sweep")->capture_default_str();
  app.add_option("--sweep-points", a.sweep_points, "points of the sweep")
      ->check(CLI::Range(2, 101))->capture_default_str();
  app.add_option("--trace", a.trace_csv, "write per-timestep metrics and trajectories as CSV");
  app.add_option("--trace-episodes", a.trace_episodes, "episodes of world 0 in the trace")
      ->capture_default_str();
  app.add_option("--timeseries", a.timeseries_csv,
                 "write per-timestep means over episodes (RMSE, sqrt tr Σ, visibility) as CSV");
  app.add_flag("-q,--quiet", a.quiet, "no progress output");
  app.add_option("--table", a.table,
                 "combine rows written by --json into one comparison table (Markdown to stdout "
                 "and --markdown, JSON to --json), with the paper's Table II figures beside rows "
                 "named noisy, clean, no_aoi, angular_only, mlp_stacked; evaluates nothing")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-paper", a.no_paper, "with --table: leave out the paper's figures");
  app.add_flag("--print-config", a.print_config,
               "print the whole environment configuration (defaults, world, --config and --set "
               "applied) as YAML that --config reads back, and exit");
  DATRI_PARSE_COMMAND_LINE(app, argc, argv);
  // Logs on stderr, data (tables, JSON, the configuration) on stdout: `> file` keeps only data.
  spdlog::set_default_logger(spdlog::stderr_color_mt("datri-eval"));

  try {
    if (!a.table.empty()) return WriteComparison(a);
    datri::world::EnvConfig cfg;
    if (!a.config.empty() || !a.overrides.empty()) cfg = LoadEvalEnv(a.config, a.overrides);
    cfg.curriculum.pinned_level = a.level;
    Validate(cfg);
    if (a.print_config) {
      std::printf("%s", datri::ToYamlText(cfg).c_str());
      return 0;
    }
    const bool tty = isatty(fileno(stderr));
    if (!a.quiet) spdlog::info("datri-eval: {} on {}", a.policy, datri::world::SummarizeEnvConfig(cfg));

    if (!a.sweep.empty()) {
      WriteSweep(cfg, a, tty);
      return 0;
    }

    std::ofstream trace;
    EvalOptions extra;
    if (!a.trace_csv.empty()) {
      trace.open(a.trace_csv);
      if (!trace) throw std::runtime_error("cannot write " + a.trace_csv);
      datri::world::WriteTraceHeader(trace, cfg.num_agents);
      extra.trace_episodes = a.trace_episodes;
      const int c = cfg.num_agents;
      const double dt = cfg.dt_s;
      // The format is the one datri-launch --trace writes from a distributed run
      // (agents/world/trace.h): a lockstep run's trace equals this one for the same seed.
      extra.trace = [&trace, c, dt](int, const datri::world::TraceRow& r) {
        datri::world::WriteTraceRow(trace, r, c, dt);
      };
    }
    const EvalResult res = RunOnce(cfg, a, tty, &extra);
    const TableRow row = MakeRow(a.name.empty() ? a.policy : a.name, res);
    const std::string md = MarkdownTable({row});
    std::printf("%s", md.c_str());
    std::printf("%s", TrackerLine(row).c_str());
    std::printf("(%lld world steps in %.1f s, %.0f steps/s)\n", static_cast<long long>(res.steps),
                res.wall_s, res.steps / std::max(res.wall_s, 1e-9));
    // The detector's random misses are drawn alike for every policy on a seed: no policy's tri
    // valid can pass this figure, which tells how much room a policy has left.
    std::printf("tri valid ceiling set by the misses no action can change (occlusion, recall above its maximum): %.2f %% (%.2f points above "
                "this policy)\n",
                row.valid_ceiling_pct.mean,
                row.valid_ceiling_pct.mean - row.metrics.tri_valid_pct.mean);
    nlohmann::json j = RowJson(row);
    j["config"] = datri::world::SummarizeEnvConfig(cfg);
    j["seed"] = a.seed;
    datri::AddBuildInfo(j);
    std::map<std::string, int> reasons;
    for (auto r : res.end_reasons) ++reasons[ToString(r)];
    j["end_reasons"] = reasons;
    if (!a.json_out.empty()) {
      std::ofstream f(a.json_out);
      if (!f) throw std::runtime_error("cannot write " + a.json_out);
      f << j.dump(2) << "\n";
    } else if (!a.quiet) {
      std::printf("%s\n", j.dump().c_str());
    }
    if (!a.timeseries_csv.empty()) {
      std::ofstream f(a.timeseries_csv);
      if (!f) throw std::runtime_error("cannot write " + a.timeseries_csv);
      f << "step,t_s,episodes,valid,rmse_m,sqrt_trace_m,visibility_pct\n";
      for (int k = 0; k < res.profile.num_steps(); ++k)
        f << k + 1 << "," << (k + 1) * cfg.dt_s << "," << res.profile.EpisodesAt(k) << ","
          << res.profile.ValidAt(k) << "," << res.profile.RmseAt(k) << ","
          << res.profile.SqrtTraceAt(k) << "," << res.profile.VisibilityPctAt(k) << "\n";
    }
    if (!a.markdown_out.empty()) {
      std::ofstream f(a.markdown_out);
      if (!f) throw std::runtime_error("cannot write " + a.markdown_out);
      f << md;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "datri-eval: error: %s\n", e.what());
    return 1;
  }
}
