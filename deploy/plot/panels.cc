#include "deploy/plot/panels.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "deploy/plot/csv_table.h"

namespace datri::plot {

namespace {

// Lines of this few points show their points: a line between three updates hides that there
// are three.
constexpr int kMarkedPoints = 30;

int FinitePoints(const Line& l) {
  int n = 0;
  for (std::size_t k = 0; k < l.x.size() && k < l.y.size(); ++k)
    n += std::isfinite(l.x[k]) && std::isfinite(l.y[k]);
  return n;
}

std::string LineBlock(const std::string& name, const Line& l) {
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < l.x.size() && k < l.y.size(); ++k) {
    std::vector<double> r = {l.x[k], l.y[k]};
    if (!l.err.empty()) r.push_back(k < l.err.size() && std::isfinite(l.err[k]) ? l.err[k] : 0.0);
    rows.push_back(std::move(r));
  }
  return DataBlock(name, rows);
}

struct XRange {
  double lo = 0.0, hi = 0.0, max_abs = 0.0;
  bool integers = true;  // every x a whole number (updates, steps)
};

XRange RangeOfX(const Panel& p) {
  XRange r;
  bool first = true;
  for (const auto& l : p.lines)
    for (double x : l.x) {
      if (!std::isfinite(x)) continue;
      r.lo = first ? x : std::min(r.lo, x);
      r.hi = first ? x : std::max(r.hi, x);
      first = false;
      r.max_abs = std::max(r.max_abs, std::abs(x));
      r.integers = r.integers && x == std::round(x);
    }
  return r;
}

// 1, 2 or 5 times a power of ten, the first at or above `raw`.
double NiceStep(double raw) {
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string PanelCommands(const Panel& p, int index) {
  std::ostringstream s;
  s << "set title " << Quote(p.title) << "\nset xlabel " << Quote(p.xlabel) << "\nset ylabel "
    << Quote(p.ylabel) << "\nunset arrow\n";
  // Step counts in the hundreds of thousands: 200k, not 200000, or the tick labels run together.
  const XRange x = RangeOfX(p);
  if (x.max_abs >= 1e4)
    s << "set format x '%.0s%c'\nset xtics " << NiceStep(x.max_abs / 3) << "\n";
  else if (x.integers && x.hi > x.lo)  // no tick between two updates
    s << "set format x '%.0f'\nset xtics " << std::max(1.0, NiceStep((x.hi - x.lo) / 4)) << "\n";
  else
    s << "set format x '% h'\nset xtics autofreq\n";
  if (p.reference_x)
    s << "set arrow from " << *p.reference_x << ", graph 0 to " << *p.reference_x
      << ", graph 1 nohead dashtype 2 lc rgb '#555555'\n";
  std::vector<std::string> items;
  for (std::size_t i = 0; i < p.lines.size(); ++i) {
    const Line& l = p.lines[i];
    if (FinitePoints(l) == 0) continue;
    std::ostringstream block, item;
    block << "p" << index << "_" << i;
    s << LineBlock(block.str(), l);
    item << "$" << block.str()
         << (!l.err.empty()                     ? " using 1:2:3 with yerrorlines pt 7 ps 0.6"
             : FinitePoints(l) <= kMarkedPoints ? " using 1:2 with linespoints pt 7 ps 0.6"
                                                : " using 1:2 with lines")
         << " lc " << i + 1 << " title " << Quote(l.label);
    items.push_back(item.str());
  }
  if (items.empty()) {
    // An empty panel still shows its axes, so the layout of the figure stays the paper's.
    s << "set label 1 'no data' at graph 0.5, graph 0.5 center\n"
      << "plot [0:1] [0:1] NaN notitle\nunset label 1\n";
    return s.str();
  }
  s << "plot ";
  for (std::size_t i = 0; i < items.size(); ++i) s << (i ? ", \\\n     " : "") << items[i];
  s << "\n";
  return s.str();
}

}  // namespace

std::string PanelsScript(const std::vector<Panel>& panels, const FigureOptions& o,
                         const std::string& title) {
  const int n = static_cast<int>(panels.size());
  const int cols = n <= 3 ? n : 2;
  const int rows = (n + cols - 1) / cols;
  std::ostringstream s;
  s << TerminalCommands(o) << "set multiplot layout " << rows << "," << cols << " title "
    << Quote(title) << "\n";
  // Several inputs: a key under every panel (the panels keep one size, and no key hides data);
  // a single input needs none.
  std::size_t lines = 0;
  for (const auto& p : panels) lines = std::max(lines, p.lines.size());
  s << (lines > 1 ? "set key below horizontal font ',9' samplen 2\n" : "unset key\n");
  for (int i = 0; i < n; ++i) s << PanelCommands(panels[i], i);
  s << "unset multiplot\n";
  return s.str();
}

void DrawPanels(const std::vector<Panel>& panels, const FigureOptions& o,
                const std::string& title) {
  int points = 0;
  for (const auto& p : panels)
    for (const auto& l : p.lines) points += FinitePoints(l);
  if (points == 0) throw PlotError(o.output + ": nothing to draw (every value is missing)");
  RunGnuplot(PanelsScript(panels, o, title), o.output);
}

std::string LabelOf(const std::string& path) {
  const std::filesystem::path p(path);
  std::string stem = p.stem().string();
  // trainer/policies/noisy.curves.csv is the run "noisy".
  if (const std::string suffix = ".curves"; stem.size() > suffix.size() && stem.ends_with(suffix))
    stem.resize(stem.size() - suffix.size());
  if (stem == "curves" || stem == "progress" || stem == "training_progress" || stem.empty()) {
    const std::string dir = p.parent_path().filename().string();
    return dir.empty() ? stem : dir;
  }
  return stem;
}

}  // namespace datri::plot
