// Table II as bars: RMSE (± sd), tri valid, visibility and convergence per method, each beside
// the paper's figure where datri-eval --table matched one.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "deploy/plot/csv_table.h"
#include "deploy/plot/figures.h"

namespace datri::plot {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kTableWhat = "a datri-eval --json row or a datri-eval --table --json file";

struct Metric {
  const char* key;
  const char* title;
};
constexpr Metric kMetrics[] = {{"rmse_m", "(a) RMSE (m)"},
                               {"tri_valid_pct", "(b) tri valid (%)"},
                               {"visibility_pct", "(c) visibility (%)"},
                               {"convergence_steps", "(d) convergence (steps)"}};

struct Bars {
  std::string method;
  double ours[4], ours_sd[4], paper[4], paper_sd[4];
};

// A --json row holds {"mean", "std"} per metric; the paper's figures are plain numbers.
void ReadOurs(const nlohmann::json& j, const std::string& where, Bars& b) {
  for (int m = 0; m < 4; ++m) {
    const char* k = kMetrics[m].key;
    if (!j.contains(k) || !j[k].is_object() || !j[k].contains("mean") || !j[k]["mean"].is_number())
      throw PlotError(where + ": no field '" + k + ".mean' (is it " + kTableWhat + "?)");
    b.ours[m] = j[k]["mean"].get<double>();
    b.ours_sd[m] =
        j[k].contains("std") && j[k]["std"].is_number() ? j[k]["std"].get<double>() : 0.0;
  }
}

void ReadPaper(const nlohmann::json& j, Bars& b) {
  for (int m = 0; m < 4; ++m) {
    const char* k = kMetrics[m].key;
    b.paper[m] = j.contains(k) && j[k].is_number() ? j[k].get<double>() : kNaN;
    b.paper_sd[m] = 0.0;
  }
  if (j.contains("rmse_std_m") && j["rmse_std_m"].is_number())
    b.paper_sd[0] = j["rmse_std_m"].get<double>();
}

Bars RowBars(const nlohmann::json& row, const nlohmann::json& ours, const std::string& where) {
  Bars b;
  if (!row.contains("method") || !row["method"].is_string())
    throw PlotError(where + ": no field 'method' (is it " + kTableWhat + "?)");
  b.method = row["method"].get<std::string>();
  ReadOurs(ours, where, b);
  for (int m = 0; m < 4; ++m) b.paper[m] = b.paper_sd[m] = kNaN;
  if (row.contains("paper") && row["paper"].is_object()) ReadPaper(row["paper"], b);
  return b;
}

void ReadFile(const std::string& path, std::vector<Bars>& out) {
  std::ifstream f(path);
  if (!f) throw PlotError(path + ": cannot read");
  nlohmann::json j;
  try {
    f >> j;
  } catch (const std::exception&) {
    throw PlotError(path + ": not JSON (is it " + kTableWhat + "?)");
  }
  if (j.is_object()) {
    out.push_back(RowBars(j, j, path));
    return;
  }
  if (!j.is_array() || j.empty()) throw PlotError(path + ": expected " + kTableWhat);
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string where = path + ": row " + std::to_string(i);
    if (!j[i].is_object() || !j[i].contains("ours"))
      throw PlotError(where + ": no field 'ours' (is it " + kTableWhat + "?)");
    out.push_back(RowBars(j[i], j[i]["ours"], where));
  }
}

// Method names become data-file strings: a double quote would end one.
std::string DataString(std::string s) {
  for (char& c : s)
    if (c == '"' || c == '\n') c = '\'';
  return "\"" + s + "\"";
}

std::string Block(const std::vector<Bars>& rows, int m) {
  std::ostringstream s;
  s.precision(10);
  s << "$m" << m << " << EOD\n";
  for (const auto& b : rows)
    s << DataString(b.method) << " " << b.ours[m] << " " << b.ours_sd[m] << " " << b.paper[m] << " "
      << b.paper_sd[m] << "\n";
  s << "EOD\n";
  return s.str();
}

}  // namespace

void PlotTable(const std::vector<std::string>& inputs, const FigureOptions& o) {
  ValidateFigureOptions(o);
  if (inputs.empty()) throw PlotError("table: no file given");
  std::vector<Bars> rows;
  for (const auto& in : inputs) ReadFile(in, rows);
  bool paper = false;
  for (const auto& b : rows) paper = paper || std::isfinite(b.paper[0]);
  std::ostringstream s;
  s << TerminalCommands(o);
  for (int m = 0; m < 4; ++m) s << Block(rows, m);
  s << "set style data histograms\nset style histogram errorbars gap 1 lw 1\n"
       "set style fill solid 0.8 border -1\nset yrange [0:*]\nset xtics rotate by -15 scale 0\n"
       "set multiplot layout 2,2 title 'Table II'\n";
  for (int m = 0; m < 4; ++m) {
    s << (m == 0 ? "set key top right box opaque\n" : "unset key\n") << "set title "
      << Quote(kMetrics[m].title) << "\nplot $m" << m << " using 2:3:xtic(1) title 'ours'";
    if (paper) s << ", '' using 4:5 title 'paper'";
    s << "\n";
  }
  s << "unset multiplot\n";
  RunGnuplot(s.str(), o.output);
}

}  // namespace datri::plot
