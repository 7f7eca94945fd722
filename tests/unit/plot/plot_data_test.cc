// datri_plot's data side, against hand-computed references: columns found by name whatever their
// order, missing values kept as gaps (never zeros), per-timestep means of a trace with the
// estimator's definitions, and the errors that name the file and the column.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>

#include "deploy/plot/csv_table.h"
#include "deploy/plot/figures.h"
#include "deploy/plot/gnuplot.h"
#include "deploy/plot/trace_data.h"

namespace datri::plot {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const PlotError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CsvTable, ColumnsByNameEmptyFieldsAreMissing) {
  std::istringstream in("b,a,c\n1,2,\n3.5,-4,7\n");
  const CsvTable t = CsvTable::Parse(in, "x.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.Column("a"), (std::vector<double>{2, -4}));
  EXPECT_EQ(t.Column("b"), (std::vector<double>{1, 3.5}));
  const auto c = t.Column("c");
  EXPECT_TRUE(std::isnan(c[0]));
  EXPECT_EQ(c[1], 7);
}

TEST(CsvTable, ErrorsNameTheFileTheLineAndTheColumn) {
  std::istringstream in("a,b\n1,x\n");
  const CsvTable t = CsvTable::Parse(in, "f.csv");
  EXPECT_EQ(ErrorOf([&] { t.Column("zz", "a sweep"); }), "f.csv: no column 'zz' (is it a sweep?)");
  EXPECT_EQ(ErrorOf([&] { t.Column("b"); }), "f.csv:2: column 'b': 'x' is not a number");
  std::istringstream ragged("a,b\n1\n");
  EXPECT_EQ(ErrorOf([&] { CsvTable::Parse(ragged, "g.csv"); }),
            "g.csv:2: 1 fields, the header has 2");
  EXPECT_EQ(ErrorOf([] { CsvTable::Read("/nonexistent/h.csv"); }),
            "/nonexistent/h.csv: cannot read");
}

TEST(Gnuplot, QuotingKeepsAnyPathOneString) {
  EXPECT_EQ(Quote("a b/c.png"), "'a b/c.png'");
  EXPECT_EQ(Quote("it's"), "'it''s'");
  EXPECT_EQ(Quote("x\ny"), "'x y'");
  EXPECT_EQ(Quote("$(rm -rf) `x` \\"), "'$(rm -rf) `x` \\'");
}

TEST(Gnuplot, DataBlockLeavesOutRowsWithoutAValue) {
  const double nan = std::nan("");
  EXPECT_EQ(DataBlock("d", {{1, 2}, {2, nan}, {3, 4.5}}), "$d << EOD\n1 2\n3 4.5\nEOD\n");
}

// An update in which no episode ended is a gap, whether written empty (now) or as zeros with
// episodes = 0 (files from before); the validity is in percent.
TEST(Figures, CurvesSkipUpdatesWithoutEpisodes) {
  const std::string path =
      Write("plot_curves.csv",
            "update,global_step,episodes,episode_return,valid_tri_rate,episode_length,mean_reward\n"
            "1,10,0,,,,0.1\n2,20,0,0,0,0,0.2\n3,30,4,12.5,0.5,300,0.3\n");
  const PanelFigure f = CurvesPanels({path});
  ASSERT_EQ(f.panels.size(), 3u);
  const Line& ret = f.panels[0].lines.at(0);
  EXPECT_EQ(ret.x, (std::vector<double>{10, 20, 30}));
  EXPECT_TRUE(std::isnan(ret.y[0]));
  EXPECT_TRUE(std::isnan(ret.y[1]));
  EXPECT_EQ(ret.y[2], 12.5);
  EXPECT_TRUE(std::isnan(f.panels[1].lines[0].y[1]));
  EXPECT_EQ(f.panels[1].lines[0].y[2], 50.0);
  EXPECT_EQ(f.panels[2].lines[0].y[2], 300.0);
  EXPECT_EQ(ret.label, "plot_curves");
}

// datri-eval --timeseries writes 0 m at a step no episode had valid: a gap, not 0 m.
TEST(Figures, TimeseriesStepsWithoutValidEpisodesAreGaps) {
  const std::string path = Write("plot_ts.csv",
                                 "step,t_s,episodes,valid,rmse_m,sqrt_trace_m,visibility_pct\n"
                                 "1,0.5,2,0,0,0,0\n2,1.0,2,1,0.8,1.5,50\n");
  const PanelFigure f = TimeseriesPanels({path});
  ASSERT_EQ(f.panels.size(), 3u);  // no distance in this file
  EXPECT_TRUE(std::isnan(f.panels[0].lines[0].y[0]));
  EXPECT_EQ(f.panels[0].lines[0].y[1], 0.8);
  EXPECT_TRUE(std::isnan(f.panels[1].lines[0].y[0]));
  EXPECT_EQ(f.panels[2].lines[0].y[0], 0.0);  // visibility 0 % is a value
}

TEST(Figures, SweepDrawsErrorBarsAndTheDefaultAsReference) {
  const std::string path = Write("plot_speed.csv",
                                 "target_speed_mps,N,rmse_m,rmse_std_m,sqrt_trace_m,visibility_"
                                 "pct\n0,4,1,0.1,2,90\n12,4,2,0.3,3,60\n");
  const PanelFigure f = SweepPanels({path}, std::nullopt);
  EXPECT_EQ(f.panels[0].lines[0].err, (std::vector<double>{0.1, 0.3}));
  ASSERT_TRUE(f.panels[0].reference_x.has_value());
  EXPECT_EQ(*f.panels[0].reference_x, 5.0);  // target/core/config.h: 5 m/s
  EXPECT_EQ(*SweepPanels({path}, 7.5).panels[2].reference_x, 7.5);
  EXPECT_FALSE(SweepPanels({path}, std::nan("")).panels[1].reference_x.has_value());
  EXPECT_EQ(f.panels[0].lines.size(), 1u);  // no tracker column
}

TEST(Figures, SweepWithATrackerColumnDrawsTheTrackBesideTheRays) {
  const std::string path = Write("plot_delay_track.csv",
                                 "latency_mean_ms,N,rmse_m,rmse_std_m,sqrt_trace_m,visibility_pct,"
                                 "track_rmse_m\n0,4,1,0.1,2,90,0.5\n500,4,3,0.3,3,60,0.9\n");
  const PanelFigure f = SweepPanels({path}, std::nullopt);
  ASSERT_EQ(f.panels[0].lines.size(), 2u);
  EXPECT_EQ(f.panels[0].lines[1].y, (std::vector<double>{0.5, 0.9}));
  EXPECT_NE(f.panels[0].lines[1].label.find("track"), std::string::npos);
  EXPECT_EQ(f.panels[1].lines.size(), 1u);
}

// Two episodes, two steps, two agents, by hand: step 1 valid in both (errors 1 and 3 m, √trΣ 2
// and 4 m), step 2 valid in one (error 2 m); visibility needs two detections.
TEST(TraceData, PerTimestepMeansMatchAHandComputation) {
  std::ostringstream csv;
  csv << "episode,step,t_s,target_x,target_y,target_z,agent0_x,agent0_y,agent0_z,det0_valid,"
         "agent1_x,agent1_y,agent1_z,det1_valid,est_valid,est_x,est_y,est_z,est_sqrt_trace_m,"
         "est_error_m\n"
      << "0,1,0.1,0,0,0,3,4,0,1,0,0,10,1,1,1,0,0,2,1\n"
      << "0,2,0.2,0,0,0,6,8,0,1,0,0,10,0,1,2,0,0,5,2\n"
      << "1,1,0.1,0,0,0,0,0,1,1,0,0,3,0,1,3,0,0,4,3\n"
      << "1,2,0.2,0,0,0,0,0,1,1,0,0,3,1,0,,,,,\n";
  std::istringstream in(csv.str());
  const CsvTable t = CsvTable::Parse(in, "trace.csv");
  ASSERT_TRUE(IsTrace(t));
  const StepMeans m = MeansOfTrace(ReadTrace(t));
  ASSERT_EQ(m.t_s.size(), 2u);
  EXPECT_DOUBLE_EQ(m.rmse_m[0], std::sqrt((1.0 + 9.0) / 2));
  EXPECT_DOUBLE_EQ(m.rmse_m[1], 2.0);
  EXPECT_DOUBLE_EQ(m.sqrt_trace_m[0], 3.0);
  EXPECT_DOUBLE_EQ(m.sqrt_trace_m[1], 5.0);
  EXPECT_DOUBLE_EQ(m.visibility_pct[0], 50.0);
  EXPECT_DOUBLE_EQ(m.visibility_pct[1], 50.0);
  EXPECT_DOUBLE_EQ(m.distance_m[0], (5.0 + 10.0 + 1.0 + 3.0) / 4);
  EXPECT_DOUBLE_EQ(m.distance_m[1], (10.0 + 10.0 + 1.0 + 3.0) / 4);
}

TEST(TraceData, AFileOfAnotherKindIsNamed) {
  std::istringstream in("step,t_s,rmse_m\n1,0.1,2\n");
  const CsvTable t = CsvTable::Parse(in, "ts.csv");
  EXPECT_FALSE(IsTrace(t));
  EXPECT_EQ(
      ErrorOf([&] { ReadTrace(t); }),
      "ts.csv: no column 'agent0_x' (is it a datri-eval --trace or datri-launch --trace file?)");
}

}  // namespace
}  // namespace datri::plot
