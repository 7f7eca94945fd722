// Drives gnuplot (an optional runtime dependency: apt-get install gnuplot-nox): the figure's
// format and size, safe quoting of paths and labels, data as inline data blocks, and one gnuplot
// process per figure fed through a pipe (no shell, so no path is ever interpreted by one).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace datri::plot {

// Exit code of datri-plot when gnuplot cannot be found (1: bad input, 2: usage error).
inline constexpr int kGnuplotMissingExit = 3;

class GnuplotMissing : public std::runtime_error {
 public:
  GnuplotMissing();
};

struct FigureOptions {
  std::string output;  // the image file
  int width = 800;     // pixels (PNG) or SVG user units
  int height = 500;
  bool svg = false;  // SVG instead of PNG; an output ending in .svg is SVG too
};

bool IsSvg(const FigureOptions& o);
// Throws PlotError naming the field when the size is outside 100..10000 or output is empty.
void ValidateFigureOptions(const FigureOptions& o);

// The gnuplot executable: $DATRI_GNUPLOT when set, else `gnuplot` on PATH. Throws GnuplotMissing.
std::string FindGnuplot();

// A gnuplot string literal holding `s` exactly (single quotes; a quote doubled; no escapes).
std::string Quote(const std::string& s);

// `set terminal ... size W,H` and `set output '...'`, in the project's figure style.
std::string TerminalCommands(const FigureOptions& o);

// An inline data block `$name << EOD`, one line per row; rows holding a non-finite value are left
// out (a missing value is a gap the line skips, never a zero).
std::string DataBlock(const std::string& name, const std::vector<std::vector<double>>& rows);

// Runs gnuplot on `script`; throws GnuplotMissing, or PlotError with gnuplot's own message when
// it fails or leaves no output file.
void RunGnuplot(const std::string& script, const std::string& output);

}  // namespace datri::plot
