// datri-plot end to end on small fixtures: every figure kind is written as a valid PNG (signature,
// IHDR, IEND; the size read from IHDR) of the size asked for, or an SVG with that width and
// height; bad input exits 1 naming the file and the column, a usage error 2, no gnuplot 3.
// gnuplot is part of the test setup (deploy/install-deps.sh): without it these tests fail.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out;
};

Result RunPlot(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " + DATRI_PLOT_BIN + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  Result r{-1, ""};
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof(buf), p)) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Dir() {
  const fs::path d = fs::path(::testing::TempDir()) / "datri_plot_tool_test";
  fs::create_directories(d);
  return d.string();
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = Dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::uint32_t BigEndian32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
  return v;
}

struct Size {
  std::uint32_t width = 0, height = 0;
};

// The PNG's size from its IHDR chunk (the first, 13 bytes); fails the test on a malformed file.
Size PngSize(const std::string& path) {
  const std::string s = ReadAll(path);
  EXPECT_GE(s.size(), 33u + 12u) << path;
  if (s.size() < 45) return {};
  EXPECT_EQ(s.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_EQ(BigEndian32(s, 8), 13u) << path;
  EXPECT_EQ(s.substr(12, 4), "IHDR") << path;
  EXPECT_EQ(s.substr(s.size() - 8, 4), "IEND") << path;  // complete: the last chunk is there
  return {BigEndian32(s, 16), BigEndian32(s, 20)};
}

void ExpectPng(const std::string& path, std::uint32_t w, std::uint32_t h) {
  ASSERT_TRUE(fs::exists(path)) << path;
  const Size s = PngSize(path);
  EXPECT_EQ(s.width, w) << path;
  EXPECT_EQ(s.height, h) << path;
}

const char* kTimeseries =
    "step,t_s,episodes,valid,rmse_m,sqrt_trace_m,visibility_pct\n"
    "1,0.5,2,0,0,0,0\n2,1.0,2,1,0.8,1.5,50\n3,1.5,2,2,0.6,1.2,100\n";
const char* kSweep =
    "latency_mean_ms,N,rmse_m,rmse_std_m,sqrt_trace_m,tri_valid_pct,visibility_pct\n"
    "0,4,1.0,0.1,2.0,80,90\n250,4,1.5,0.2,2.5,70,80\n500,4,2.5,0.4,3.0,50,60\n";
const char* kCurves =
    "update,global_step,episodes,episode_return,valid_tri_rate,episode_length\n"
    "1,100,0,,,\n2,200,3,10,0.5,300\n3,300,2,20,0.6,400\n";
const char* kTrace =
    "episode,step,t_s,target_x,target_y,target_z,agent0_x,agent0_y,agent0_z,det0_valid,"
    "agent1_x,agent1_y,agent1_z,det1_valid,est_valid,est_x,est_y,est_z,est_sqrt_trace_m,"
    "est_error_m\n"
    "0,1,0.1,0,0,20,30,0,25,1,-30,0,25,1,1,0.5,0,20,1,0.5\n"
    "0,2,0.2,1,0,20,29,1,25,1,-29,1,25,1,1,1.2,0,20,0.9,0.2\n"
    "0,3,0.3,2,0,20,28,2,25,0,-28,2,25,1,0,,,,,\n";
const char* kRow =
    R"({"method": "noisy", "N": 8, "rmse_m": {"mean": 0.6, "std": 0.2},)"
    R"( "tri_valid_pct": {"mean": 75, "std": 5}, "visibility_pct": {"mean": 80, "std": 4},)"
    R"( "convergence_steps": {"mean": 70, "std": 10}})";
const char* kComparison =
    R"([{"method": "noisy", "ours": {"rmse_m": {"mean": 0.6, "std": 0.2}, "tri_valid_pct":)"
    R"( {"mean": 75}, "visibility_pct": {"mean": 80}, "convergence_steps": {"mean": 70}},)"
    R"( "paper": {"rmse_m": 0.547, "rmse_std_m": 0.217, "tri_valid_pct": 78.1,)"
    R"( "visibility_pct": 84.1, "convergence_steps": 75.3}}])";

TEST(DatriPlot, GnuplotIsInstalled) {
  const Result r = RunPlot("sweep " + Write("g.csv", kSweep) + " -o " + Dir() + "/g.png");
  EXPECT_EQ(r.code, 0) << "deploy/install-deps.sh installs gnuplot-nox for the tests: " << r.out;
}

TEST(DatriPlot, EveryFigureKindIsAPngOfTheRequestedSize) {
  const std::string d = Dir();
  const std::string ts = Write("ts.csv", kTimeseries), sweep = Write("sweep.csv", kSweep),
                    run = d + "/run";
  fs::create_directories(run);
  Write("run/curves.csv", kCurves);
  const std::string trace = Write("trace.csv", kTrace), row = Write("row.json", kRow),
                    cmp = Write("cmp.json", kComparison);
  const std::string size = " --width 640 --height 400";
  const std::pair<std::string, std::string> cases[] = {
      {"curves " + run + " " + run + "/curves.csv", "curves.png"},
      {"timeseries " + ts + " " + trace, "timeseries.png"},
      {"sweep " + sweep, "sweep.png"},
      {"trace " + trace + " --episode 0", "trace.png"},
      {"table " + row + " " + cmp, "table.png"}};
  for (const auto& [args, out] : cases) {
    const Result r = RunPlot(args + " -o " + d + "/" + out + size);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.out;
    ExpectPng(d + "/" + out, 640, 400);
  }
  // The default size.
  ASSERT_EQ(RunPlot("sweep " + sweep + " -o " + d + "/default.png").code, 0);
  ExpectPng(d + "/default.png", 800, 500);
}

TEST(DatriPlot, SvgByFlagOrExtensionHasTheRequestedSize) {
  const std::string d = Dir(), sweep = Write("s.csv", kSweep);
  ASSERT_EQ(RunPlot("sweep " + sweep + " -o " + d + "/s.svg --width 700 --height 300").code, 0);
  ASSERT_EQ(RunPlot("sweep " + sweep + " --svg -o " + d + "/s.img --width 700 --height 300").code,
            0);
  for (const char* name : {"/s.svg", "/s.img"}) {
    const std::string s = ReadAll(d + name);
    EXPECT_EQ(s.rfind("<?xml", 0), 0u) << name;
    const auto svg = s.find("<svg");
    ASSERT_NE(svg, std::string::npos) << name;
    const std::string open = s.substr(svg, s.find('>', svg) - svg);
    EXPECT_NE(open.find("width=\"700\""), std::string::npos) << open;
    EXPECT_NE(open.find("height=\"300\""), std::string::npos) << open;
    EXPECT_NE(s.find("</svg>"), std::string::npos) << name;
  }
}

TEST(DatriPlot, ReportWritesEveryFigureItsFolderAllows) {
  const fs::path report = fs::path(Dir()) / "report";
  fs::remove_all(report);
  fs::create_directories(report);
  std::ofstream(report / "trace.csv") << kTrace;
  std::ofstream(report / "training_progress.jsonl")
      << R"({"update": 1, "episode_return": 5, "mean_reward": 0.1, "value_loss": 2})"
      << "\n"
      << R"({"update": 2, "episode_return": 7, "mean_reward": 0.2, "value_loss": 1})"
      << "\n";
  const Result r = RunPlot("report " + report.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"timeseries.png", "trajectories.png", "training.png"}) {
    ExpectPng((report / "figures" / f).string(), 800, 500);
    EXPECT_NE(r.out.find(f), std::string::npos) << r.out;
  }
  fs::remove(report / "trace.csv");
  fs::remove(report / "training_progress.jsonl");
  const Result none = RunPlot("report " + report.string());
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.out.find("nothing to plot"), std::string::npos) << none.out;
}

TEST(DatriPlot, BadInputNamesTheFileAndTheColumn) {
  const std::string d = Dir(), sweep = Write("b.csv", kSweep), ts = Write("b_ts.csv", kTimeseries);
  Result r = RunPlot("timeseries " + sweep + " -o " + d + "/b.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find(sweep + ": no column 't_s'"), std::string::npos) << r.out;
  r = RunPlot("sweep " + ts + " -o " + d + "/b.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no column 'latency_mean_ms' or 'target_speed_mps'"), std::string::npos)
      << r.out;
  r = RunPlot("trace " + ts + " -o " + d + "/b.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no column 'agent0_x'"), std::string::npos) << r.out;
  r = RunPlot("table " + ts + " -o " + d + "/b.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find(ts + ": not JSON"), std::string::npos) << r.out;
  r = RunPlot("trace " + Write("t.csv", kTrace) + " --episode 4 -o " + d + "/b.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--episode 4"), std::string::npos) << r.out;
  r = RunPlot("curves " + d + "/no_such_run -o " + d + "/b.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no_such_run: no such file"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d + "/b.png"));
}

TEST(DatriPlot, UsageErrorsExit2AndHelpExits0) {
  const std::string sweep = Write("u.csv", kSweep);
  EXPECT_EQ(RunPlot("").code, 2);
  EXPECT_EQ(RunPlot("sweep " + sweep).code, 2);  // no --output
  const Result w = RunPlot("sweep " + sweep + " -o x.png --width 5");
  EXPECT_EQ(w.code, 2);
  EXPECT_NE(w.out.find("--width"), std::string::npos) << w.out;
  EXPECT_EQ(RunPlot("bars x.json -o x.png").code, 2);
  const Result h = RunPlot("--help");
  EXPECT_EQ(h.code, 0);
  for (const char* sub : {"curves", "timeseries", "sweep", "trace", "table", "report"})
    EXPECT_NE(h.out.find(sub), std::string::npos) << sub;
  EXPECT_EQ(RunPlot("trace --help").code, 0);
}

TEST(DatriPlot, MissingGnuplotExits3WithTheInstallHint) {
  const std::string sweep = Write("m.csv", kSweep);
  for (const char* env : {"DATRI_GNUPLOT=/nonexistent/gnuplot", "PATH=/nonexistent"}) {
    const Result r = RunPlot("sweep " + sweep + " -o " + Dir() + "/m.png", env);
    EXPECT_EQ(r.code, 3) << env;
    EXPECT_NE(r.out.find("datri-plot needs gnuplot (apt-get install gnuplot-nox)"),
              std::string::npos)
        << r.out;
  }
}

}  // namespace
