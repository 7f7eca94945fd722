// Training curves (the paper's Fig. 4): (a) total reward, (b) valid triangulation rate, (c)
// episode length, over the global step, one line per run; or, for online training, what
// datri-trainer logs per update.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "deploy/plot/csv_table.h"
#include "deploy/plot/figures.h"
#include "deploy/plot/panels.h"

namespace datri::plot {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kCurvesWhat = "datri-train's curves.csv";

enum class CurveKind { kTrain, kOnline };

struct CurveInput {
  std::string path;
  CurveKind kind;
};

CurveInput Resolve(const std::string& input) {
  if (fs::is_directory(input)) {
    for (const char* name : {"curves.csv", "progress.jsonl", "training_progress.jsonl"}) {
      const fs::path p = fs::path(input) / name;
      if (fs::exists(p))
        return {p.string(), p.extension() == ".csv" ? CurveKind::kTrain : CurveKind::kOnline};
    }
    throw PlotError(input + ": no curves.csv or progress.jsonl in this folder");
  }
  if (!fs::exists(input)) throw PlotError(input + ": no such file or folder");
  return {input, fs::path(input).extension() == ".jsonl" ? CurveKind::kOnline : CurveKind::kTrain};
}

// Rows of an update in which no episode ended carry no episode statistics (empty fields; files
// written before that was so hold zeros there, told apart by episodes == 0).
void AddTrainRun(const CurveInput& in, std::vector<Panel>& panels) {
  const CsvTable t = CsvTable::Read(in.path);
  const std::vector<double> x = t.Column("global_step", kCurvesWhat);
  const std::vector<double> episodes = t.Column("episodes", kCurvesWhat);
  std::vector<double> ret = t.Column("episode_return", kCurvesWhat);
  std::vector<double> valid = t.Column("valid_tri_rate", kCurvesWhat);
  std::vector<double> len = t.Column("episode_length", kCurvesWhat);
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (episodes[k] > 0) {
      valid[k] *= 100.0;
      continue;
    }
    ret[k] = valid[k] = len[k] = kNaN;
  }
  const std::string label = LabelOf(in.path);
  panels[0].lines.push_back({label, x, ret, {}});
  panels[1].lines.push_back({label, x, valid, {}});
  panels[2].lines.push_back({label, x, len, {}});
}

double Number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

void AddOnlineRun(const CurveInput& in, std::vector<Panel>& panels) {
  std::ifstream f(in.path);
  if (!f) throw PlotError(in.path + ": cannot read");
  Line ret{LabelOf(in.path), {}, {}, {}}, reward = ret, value = ret;
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const std::exception&) {
      throw PlotError(in.path + ":" + std::to_string(line_no) +
                      ": not JSON (is it datri-trainer's progress.jsonl?)");
    }
    if (!j.is_object() || !j.contains("update"))
      throw PlotError(in.path + ":" + std::to_string(line_no) + ": no field 'update'");
    const double u = Number(j, "update");
    ret.x.push_back(u);
    ret.y.push_back(Number(j, "episode_return"));
    reward.x.push_back(u);
    reward.y.push_back(Number(j, "mean_reward"));
    value.x.push_back(u);
    value.y.push_back(Number(j, "value_loss"));
  }
  panels[0].lines.push_back(ret);
  panels[1].lines.push_back(reward);
  panels[2].lines.push_back(value);
}

}  // namespace

PanelFigure CurvesPanels(const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw PlotError("curves: no run given");
  std::vector<CurveInput> runs;
  for (const auto& i : inputs) runs.push_back(Resolve(i));
  auto kind = [](CurveKind k) { return k == CurveKind::kTrain ? "curves.csv" : "progress.jsonl"; };
  for (const auto& r : runs)
    if (r.kind != runs.front().kind)
      throw PlotError(r.path + ": a " + kind(r.kind) + " among " + kind(runs.front().kind) +
                      " inputs (their x axes differ: plot them apart)");
  if (runs.front().kind == CurveKind::kTrain) {
    const std::string x = "global step";
    PanelFigure f{"Training curves",
                  {{"(a) total reward", x, "episode return", {}, {}, ""},
                   {"(b) valid triangulation rate", x, "valid (%)", {}, {}, ""},
                   {"(c) episode length", x, "steps", {}, {}, ""}}};
    for (const auto& r : runs) AddTrainRun(r, f.panels);
    return f;
  }
  const std::string x = "update (online training)";
  PanelFigure f{"Online training",
                {{"(a) total reward", x, "episode return", {}, {}, ""},
                 {"(b) mean reward per step", x, "reward", {}, {}, ""},
                 {"(c) value loss", x, "loss", {}, {}, ""}}};
  for (const auto& r : runs) AddOnlineRun(r, f.panels);
  return f;
}

void PlotCurves(const std::vector<std::string>& inputs, const FigureOptions& o) {
  ValidateFigureOptions(o);
  const PanelFigure f = CurvesPanels(inputs);
  DrawPanels(f.panels, o, f.title);
}

}  // namespace datri::plot
