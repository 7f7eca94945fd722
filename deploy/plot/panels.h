// Figures made of line panels side by side (the paper's Figs. 4, 6, 7 and 8): each panel has a
// title such as "(a) RMSE", axis labels, and one line per input (run, policy, file), optionally
// with error bars and a dashed vertical reference line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "deploy/plot/gnuplot.h"

namespace datri::plot {

struct Line {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> err;  // empty: no error bars; else one half-width per point
};

struct Panel {
  std::string title, xlabel, ylabel;
  std::vector<Line> lines;
  std::optional<double> reference_x;  // dashed vertical line (e.g. the training default)
  std::string reference_label;
};

struct PanelFigure {
  std::string title;
  std::vector<Panel> panels;
};

// The gnuplot script of `panels` laid out on one row (up to three) or a grid, under `title`.
// Points whose x or y is not finite are gaps, never zeros.
std::string PanelsScript(const std::vector<Panel>& panels, const FigureOptions& o,
                         const std::string& title);

// Writes the figure; throws PlotError when no panel has a single finite point to draw.
void DrawPanels(const std::vector<Panel>& panels, const FigureOptions& o, const std::string& title);

// A label for an input path: its file name without extension, or its folder's name when the
// file name is generic (curves.csv, progress.jsonl).
std::string LabelOf(const std::string& path);

}  // namespace datri::plot
