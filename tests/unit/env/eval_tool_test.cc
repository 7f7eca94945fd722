// datri-eval end to end: a short run writes a well-formed Table II row; bad input fails cleanly.
#include "datri_version.h"
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include "estimator/core/metrics.h"
#include "estimator/core/metrics_json.h"

namespace {

struct Result {
  int code;
  std::string out;
};

Result RunEval(const std::string& args) {
  const std::string cmd = std::string(DATRI_EVAL_BIN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  Result r{-1, ""};
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof(buf), p)) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string TempPath(const std::string& name) {
  return (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) + name;
}

// The conventions of every datri binary (agents/core/base/cli.h): --version exits 0 with the
// name, the version and the commit; a usage error exits 2 naming the bad option; --help exits 0.
TEST(DatriEval, VersionHelpAndUsageErrorsFollowTheConventions) {
  const Result v = RunEval("--version");
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_EQ(v.out.rfind("datri-eval " DATRI_VERSION " (commit ", 0), 0u) << v.out;
  const Result h = RunEval("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--version"), std::string::npos) << h.out;
  const Result bad = RunEval("--episodes 3 --no-such-option");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--no-such-option"), std::string::npos) << bad.out;
  const Result value = RunEval("--episodes many");
  EXPECT_EQ(value.code, 2) << value.out;
}

// --print-config is the configuration reference: every field with the world, --config and --set
// applied, in a form --config reads back to the same configuration (printed again, identical).
TEST(DatriEval, PrintConfigIsCompleteAndReadsBack) {
  const Result a = RunEval("--print-config --set spawn.max_pointing_error_deg=45");
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_EQ(a.out.rfind("world: paper\n", 0), 0u) << a.out.substr(0, 200);
  EXPECT_NE(a.out.find("max_pointing_error_deg: 45\n"), std::string::npos);
  EXPECT_NE(a.out.find("miss_mean_duration_s:"), std::string::npos);  // a detection field
  const std::string file = TempPath("datri_eval_config.yaml");
  std::ofstream(file) << a.out;
  const Result b = RunEval("--print-config --config " + file);
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_EQ(b.out, a.out);
  // The same --set with the leading env. of a run file: the same configuration.
  const Result c = RunEval("--print-config --set env.spawn.max_pointing_error_deg=45");
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(c.out, a.out);
}

// A --set key that is no field of the env suggests the closest one.
TEST(DatriEval, UnknownSetKeySuggestsTheClosestField) {
  const Result r = RunEval("--print-config --set spwn.max_pointing_error_deg=45");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("spwn.max_pointing_error_deg: unknown section or field (did you mean "
                       "'spawn'?)"),
            std::string::npos)
      << r.out;
}

TEST(DatriEval, WritesTheTableRow) {
  const std::string json = TempPath("datri_eval_row.json");
  const Result r = RunEval("--episodes 6 --envs 3 --threads 1 -q --json " + json);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| scripted | 6 |"), std::string::npos) << r.out;
  std::ifstream f(json);
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["episodes"], 6);
  EXPECT_GE(j["tri_valid_pct"]["mean"].get<double>(), 0.0);
  EXPECT_LE(j["tri_valid_pct"]["mean"].get<double>(), 100.0);
  EXPECT_EQ(j["datri_version"], DATRI_VERSION);
  EXPECT_EQ(j["git_commit"], DATRI_COMMIT);
}

// datri-eval's row and the estimator's metrics.json (estimator::AggregateJson, also embedded in
// datri-launch's report.json) name every statistic alike: each key of the estimator's aggregate,
// and each key of each of its summaries, is in the row with a value of the same kind.
TEST(DatriEval, RowUsesTheEstimatorsSummarySchema) {
  const std::string json = TempPath("datri_eval_schema.json");
  const Result r = RunEval("--episodes 3 --envs 3 --threads 1 -q --json " + json);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(json);
  const auto row = nlohmann::json::parse(f);
  datri::estimator::MetricsAggregator agg;
  datri::estimator::EpisodeAccumulator acc;
  acc.Add(true, true, 1.0, 0);
  agg.Add(acc.EndEpisode());
  const nlohmann::json estimator = datri::estimator::AggregateJson(agg.Summarize());
  for (const auto& [key, value] : estimator.items()) {
    ASSERT_TRUE(row.contains(key)) << key;
    EXPECT_EQ(row[key].is_object(), value.is_object()) << key;
    EXPECT_EQ(row[key].is_number(), value.is_number()) << key;
    if (!value.is_object()) continue;
    for (const auto& [stat, v] : value.items()) {
      ASSERT_TRUE(row[key].contains(stat)) << key << "." << stat;
      EXPECT_EQ(row[key][stat].is_number(), v.is_number()) << key << "." << stat;
    }
    EXPECT_EQ(row[key].size(), value.size()) << key;
  }
  EXPECT_EQ(row["episodes"], 3);
}

TEST(DatriEval, SweepWritesOneRowPerPoint) {
  const std::string csv = TempPath("datri_eval_sweep.csv");
  const Result r =
      RunEval("--episodes 2 --envs 2 --threads 1 -q --sweep speed --sweep-points 3 --sweep-csv " + csv);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(csv);
  std::string line;
  int lines = 0;
  while (std::getline(f, line)) ++lines;
  EXPECT_EQ(lines, 4);  // header + 3 speeds
}

TEST(DatriEval, BadConfigNamesTheField) {
  const std::string cfg = TempPath("datri_eval_bad.yaml");
  std::ofstream(cfg) << "reward:\n  s_tri: -1\n";
  const Result r = RunEval("--config " + cfg + " --episodes 1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("reward.s_tri"), std::string::npos) << r.out;
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// --set on the env gives the same evaluation as the field written into the file, for an env
// file and for a run file (with or without the env. prefix), and it changes the result.
TEST(DatriEval, SetOverridesEqualTheEditedFile) {
  const std::string args = " --episodes 4 --envs 2 --threads 1 --seed 3 -q --json ";
  const std::string env_file = TempPath("datri_eval_wide.yaml");
  std::ofstream(env_file) << "spawn:\n  max_pointing_error_deg: 40\n";
  const std::string run_file = TempPath("datri_eval_run.yaml");
  std::ofstream(run_file) << "env:\n  spawn: {max_pointing_error_deg: 25}\ntrainer: {}\n";
  struct Case {
    std::string args, json;
  };
  const Case cases[] = {
      {"--config " + env_file, TempPath("datri_eval_file.json")},
      {"--set spawn.max_pointing_error_deg=40", TempPath("datri_eval_set.json")},
      {"--config " + run_file + " --set env.spawn.max_pointing_error_deg=40",
       TempPath("datri_eval_run_set.json")},
      {"--config " + run_file + " --set spawn.max_pointing_error_deg=40",
       TempPath("datri_eval_run_set2.json")},
      {"", TempPath("datri_eval_default.json")},
  };
  for (const Case& c : cases) {
    const Result r = RunEval(c.args + args + c.json);
    ASSERT_EQ(r.code, 0) << c.args << "\n" << r.out;
  }
  const std::string reference = ReadAll(cases[0].json);
  ASSERT_FALSE(reference.empty());
  for (int i = 1; i < 4; ++i) EXPECT_EQ(ReadAll(cases[i].json), reference) << cases[i].args;
  EXPECT_NE(ReadAll(cases[4].json), reference) << "the spawn override had no effect";
}

TEST(DatriEval, MisspeltSetKeyNamesTheField) {
  const Result r = RunEval("--set spawn.max_pointing_eror_deg=90 --episodes 1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("spawn.max_pointing_eror_deg"), std::string::npos) << r.out;
  const Result bad = RunEval("--set spawn --episodes 1");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("KEY=VALUE"), std::string::npos) << bad.out;
}

// A row whose episodes never triangulated shows no RMSE instead of 0 m.
TEST(DatriEval, TableShowsNoRmseWithoutAnEstimate) {
  const std::string row = TempPath("datri_eval_blind.json");
  const Result r = RunEval("--episodes 2 --envs 2 --threads 1 -q --json " + row);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(row);
  nlohmann::json j = nlohmann::json::parse(in);
  j["method"] = "blind";
  j["rmse_m"] = {{"mean", 0.0}, {"std", 0.0}, {"n", 0}, {"n_kept", 0}, {"p5", 0.0}, {"p95", 0.0}};
  std::ofstream(row) << j.dump();
  const std::string md = TempPath("datri_eval_blind.md");
  const Result t = RunEval("--table " + row + " --markdown " + md);
  ASSERT_EQ(t.code, 0) << t.out;
  EXPECT_NE(ReadAll(md).find("| blind | 2 | – |"), std::string::npos) << ReadAll(md);
}

// The trace (agents/world/trace.h) holds each step of each episode, the last one flagged as
// truncated; within an episode no agent moves faster than its speed limit, and each held
// record's AoI is the age of its generation step. A broken row assembly (a reset world's state in
// the last row, AoI from the wrong clock, rewards of the wrong step) fails one of these.
TEST(DatriEval, TraceRowsFollowTheEpisodes) {
  const std::string csv = TempPath("datri_eval_trace.csv");
  const Result r = RunEval("--episodes 2 --envs 1 --threads 1 -q --set episode_s=1.0 --trace " +
                           csv + " --trace-episodes 2");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line.rfind("episode,step,t_s,target_x", 0), 0u) << line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    // 3 + target 3 + 2 agents x 8 + estimate 6 + track 9 + 2 rewards + 2 flags
    ASSERT_EQ(cells.size(), 41u) << line;
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 60u);  // 2 episodes x 30 steps of 1/30 s
  const double dt = 1.0 / 30.0;
  // Full difficulty randomises each velocity scale by up to x1.15.
  const double max_step_m = 1.15 * std::hypot(6.0, 6.0, 2.0) / 30.0 + 1e-6;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const int step = static_cast<int>(k % 30) + 1;
    EXPECT_EQ(rows[k][0], std::to_string(k / 30)) << k;
    EXPECT_EQ(rows[k][1], std::to_string(step)) << k;
    EXPECT_EQ(rows[k][39], "0") << k;                        // terminated
    EXPECT_EQ(rows[k][40], step == 30 ? "1" : "0") << k;     // truncated
    EXPECT_FALSE(rows[k][37].empty() || rows[k][38].empty()) << k;  // both rewards
    for (int a = 0; a < 2; ++a) {
      const int c = 6 + 8 * a;
      const long long aoi_ns = std::stoll(rows[k][c + 6]);
      if (aoi_ns >= 0) {
        const int gen = std::stoi(rows[k][c + 7]);
        EXPECT_LE(gen, step) << k;
        EXPECT_NEAR(aoi_ns * 1e-9, (step - gen) * dt, 1e-6) << k;
      }
      if (step == 1) continue;
      double d2 = 0.0;
      for (int j = 0; j < 3; ++j) {
        const double dp = std::stod(rows[k][c + j]) - std::stod(rows[k - 1][c + j]);
        d2 += dp * dp;
      }
      EXPECT_LE(std::sqrt(d2), max_step_m) << "row " << k << " agent " << a;
    }
  }
}

TEST(DatriEval, MissingPolicyFileFailsCleanly) {
  const Result r = RunEval("--policy /nonexistent.policy --episodes 1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("nonexistent.policy"), std::string::npos) << r.out;
}

// The shipped policy was trained without the monocular fallback: same observation size, other
// meaning of one block, so only the recorded layout can tell; it must be refused by name.
TEST(DatriEval, PolicyOfAnotherLayoutIsRefused) {
  const std::string policy = std::string(DATRI_SOURCE_DIR) + "/trainer/policies/noisy.policy";
  const std::string config = std::string(DATRI_SOURCE_DIR) + "/trainer/configs/noisy.yaml";
  const Result r = RunEval("--config " + config + " --policy " + policy +
                           " --episodes 1 --set observation.monocular_fallback=true");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("triangulation_or_monocular"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("monocular_fallback"), std::string::npos) << r.out;
  const Result ok = RunEval("--config " + config + " --policy " + policy + " --episodes 1");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

}  // namespace
