// datri-eval end to end: a short run writes a well-formed Table II row; bad input fails cleanly.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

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

TEST(DatriEval, WritesTheTableRow) {
  const std::string json = TempPath("datri_eval_row.json");
  const Result r = RunEval("--episodes 6 --envs 3 --threads 1 -q --json " + json);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| scripted | 6 |"), std::string::npos) << r.out;
  std::ifstream f(json);
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["N"], 6);
  EXPECT_GE(j["tri_valid_pct"]["mean"].get<double>(), 0.0);
  EXPECT_LE(j["tri_valid_pct"]["mean"].get<double>(), 100.0);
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

TEST(DatriEval, MissingPolicyFileFailsCleanly) {
  const Result r = RunEval("--policy /nonexistent.policy --episodes 1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("nonexistent.policy"), std::string::npos) << r.out;
}

}  // namespace
