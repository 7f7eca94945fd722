// Trajectories of one episode of a trace (the paper's Fig. 5): target, agents and the fused
// estimate in 3D and from above, the start of each path marked.
#include <cmath>
#include <sstream>

#include "deploy/plot/csv_table.h"
#include "deploy/plot/figures.h"
#include "deploy/plot/trace_data.h"

namespace datri::plot {

namespace {

using Rows = std::vector<std::vector<double>>;

struct Paths {
  Rows target, estimate, starts;
  std::vector<Rows> agents;
};

Paths PathsOf(const TraceColumns& c, double episode) {
  Paths p;
  p.agents.resize(c.num_agents);
  for (std::size_t r = 0; r < c.episode.size(); ++r) {
    if (c.episode[r] != episode) continue;
    p.target.push_back({c.target[0][r], c.target[1][r], c.target[2][r]});
    for (int a = 0; a < c.num_agents; ++a)
      p.agents[a].push_back({c.agent[0][a][r], c.agent[1][a][r], c.agent[2][a][r]});
    if (c.est_valid[r] > 0.5) p.estimate.push_back({c.est[0][r], c.est[1][r], c.est[2][r]});
  }
  if (!p.target.empty()) p.starts.push_back(p.target.front());
  for (const auto& a : p.agents)
    if (!a.empty()) p.starts.push_back(a.front());
  return p;
}

// The plot items of both views; `columns` is "1:2:3" (3D) or "1:2" (top view).
std::string Items(const Paths& p, const std::string& columns) {
  std::ostringstream s;
  s << "$target using " << columns << " with lines lc rgb '#000000' lw 2 title 'target'";
  for (std::size_t a = 0; a < p.agents.size(); ++a)
    s << ", \\\n  $agent" << a << " using " << columns << " with lines lc " << a + 1
      << " title 'agent " << a << "'";
  if (!p.estimate.empty())
    s << ", \\\n  $estimate using " << columns
      << " with points pt 7 ps 0.25 lc rgb '#909090' title 'estimate (valid)'";
  s << ", \\\n  $starts using " << columns
    << " with points pt 5 ps 1.2 lc rgb '#000000' title 'start'";
  return s.str();
}

}  // namespace

void PlotTrace(const std::string& input, int episode, const FigureOptions& o) {
  ValidateFigureOptions(o);
  const TraceColumns c = ReadTrace(CsvTable::Read(input));
  if (c.episode.empty()) throw PlotError(input + ": no rows");
  const double ep = episode >= 0 ? episode : c.episode.front();
  const Paths p = PathsOf(c, ep);
  if (p.target.empty())
    throw PlotError(input + ": --episode " + std::to_string(episode) + ": no rows of that episode");
  std::ostringstream s;
  s << TerminalCommands(o) << DataBlock("target", p.target) << DataBlock("estimate", p.estimate)
    << DataBlock("starts", p.starts);
  for (std::size_t a = 0; a < p.agents.size(); ++a)
    s << DataBlock("agent" + std::to_string(a), p.agents[a]);
  s << "set multiplot layout 1,2 title "
    << Quote("Trajectories, episode " + std::to_string(static_cast<long long>(ep)) +
             " (world frame, ENU)")
    << "\nset title '3D'\nset view 60,30\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n"
       "set zlabel 'z (m)' rotate parallel\nset ticslevel 0\nunset key\n"
    << "splot " << Items(p, "1:2:3") << "\n"
    << "set title 'top view'\nset size ratio -1\nset key below horizontal font ',9' samplen 2\n"
    << "plot " << Items(p, "1:2") << "\nunset multiplot\n";
  RunGnuplot(s.str(), o.output);
}

}  // namespace datri::plot
