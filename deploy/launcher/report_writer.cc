#include "deploy/launcher/report_writer.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "agents/core/base/build_info.h"
#include "agents/core/base/yaml_config.h"
#include "agents/world/scoring.h"
#include "deploy/plot/report_figures.h"

namespace datri::deploy {

namespace fs = std::filesystem;

namespace {

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

// The figures' inputs, kept in the report folder so that it stands alone (and datri-plot report
// redraws it). Files of an earlier run in the same folder are removed first.
void WriteFigureInputs(const RunRecord& run) {
  const fs::path trace = run.report / plot::kReportTrace;
  const fs::path training = run.report / plot::kReportTraining;
  fs::remove(trace);
  fs::remove(training);
  fs::remove_all(run.report / "figures");
  if (run.trace && run.trace->rows() > 0) {
    std::ofstream f(trace);
    run.trace->Write(f);
  }
  const fs::path progress = run.output / "trainer" / "progress.jsonl";
  if (run.scenario.system.online_training && fs::exists(progress))
    fs::copy_file(progress, training, fs::copy_options::overwrite_existing);
}

std::vector<plot::ReportFigure> MakeFigures(const RunRecord& run) {
  if (run.options.no_figures) return {};
  WriteFigureInputs(run);
  try {
    return plot::PlotReport(run.report.string(), plot::FigureOptions{});
  } catch (const plot::GnuplotMissing& e) {
    spdlog::warn("report without figures: {}", e.what());
  } catch (const std::exception& e) {
    spdlog::warn("report without figures: {}", e.what());
  }
  return {};
}

void WriteMetricsTable(std::ostream& md, const RunRecord& run, const nlohmann::json& metrics) {
  if (!metrics.is_object()) {
    md << "No metrics (the estimator did not finish).\n\n";
    return;
  }
  const auto& sc = run.scenario;
  const auto& a = metrics["aggregate"];
  char row[512];
  std::snprintf(row, sizeof row, "| %s | %.3f ± %.3f | %.1f | %.1f | %.1f | %.3f | %.1f | %d |\n",
                sc.Scripted() ? "scripted" : sc.PolicyPath().c_str(),
                a["rmse_m"]["mean"].get<double>(), a["rmse_m"]["std"].get<double>(),
                a["tri_valid_pct"]["mean"].get<double>(), a["visibility_pct"]["mean"].get<double>(),
                a["convergence_steps"]["mean"].get<double>(),
                a["collisions_pct"]["mean"].get<double>(), a["track_loss"]["mean"].get<double>(),
                a["episodes"].get<int>());
  md << "| policy | RMSE (m) | Tri valid % | Visibility % | Conv. steps | Coll. % | Track loss | "
        "episodes |\n"
     << "|---|---|---|---|---|---|---|---|\n"
     << row << "\n";
  if (metrics.contains("estimator_aoi_ms")) {
    const auto& g = metrics["estimator_aoi_ms"];
    char line[320];
    std::snprintf(line, sizeof line,
                  "Age of the records the estimator held (every scored step, outages included): "
                  "p50 %.0f ms, p95 %.0f ms, p99 %.0f ms, max %.0f ms; stale steps (a record "
                  "older than %.2f s, counted as not valid) %.2f %%.\n\n",
                  g["p50"].get<double>(), g["p95"].get<double>(), g["p99"].get<double>(),
                  g["max"].get<double>(), world::StaleBoundS(sc.env),
                  a.contains("stale_pct") ? a["stale_pct"]["mean"].get<double>() : 0.0);
    md << line;
  }
}

// The run's episodes that metrics.json does not hold (a crash or restart of the estimator).
std::vector<int> MissingEpisodes(const RunRecord& run, const nlohmann::json& metrics) {
  std::vector<bool> scored(static_cast<std::size_t>(run.scenario.system.episodes), false);
  if (metrics.is_object() && metrics.contains("episodes"))
    for (const auto& e : metrics["episodes"]) {
      const int id = e.value("episode_id", -1);
      if (id >= 0 && id < static_cast<int>(scored.size())) scored[static_cast<std::size_t>(id)] = true;
    }
  std::vector<int> missing;
  for (std::size_t i = 0; i < scored.size(); ++i)
    if (!scored[i]) missing.push_back(static_cast<int>(i));
  return missing;
}

void WriteRestarts(std::ostream& md, const RunRecord& run, const std::vector<int>& missing,
                   const nlohmann::json& metrics) {
  if (run.restarts.empty() && (missing.empty() || !metrics.is_object())) return;
  md << "## Failures and restarts\n\n";
  for (const auto& r : run.restarts) {
    const std::string when =
        r.episode < 0 ? "before the first episode" : "in episode " + std::to_string(r.episode);
    char line[256];
    std::snprintf(line, sizeof line,
                  "- %s failed (%s) %.1f s after the launch, %s; restarted (%d of %d)\n",
                  r.name.c_str(), r.status.c_str(), r.at_s, when.c_str(), r.restart,
                  run.scenario.system.max_restarts);
    md << line;
  }
  if (!missing.empty()) {
    md << "\nEpisodes without metrics (" << missing.size() << " of "
       << run.scenario.system.episodes << "):";
    for (int id : missing) md << " " << id;
    md << ". An estimator that joins an episode under way does not score it; the table above "
          "covers the others.\n";
  }
  md << "\n";
}

void WriteChannelTable(std::ostream& md, const nlohmann::json& channel) {
  if (!channel.is_object()) return;
  if (channel.value("restarts", 0) > 0)
    md << "The channel was restarted " << channel["restarts"].get<int>()
       << " time(s); the table covers the time since its last start (the earlier statistics are "
          "in channel.1.json, ...).\n\n";
  md << "Channel added latency (wall): p50 "
     << channel["added_latency_wall_ms"]["p50"].get<double>() << " ms, p99 "
     << channel["added_latency_wall_ms"]["p99"].get<double>() << " ms\n\n"
     << "| link | sent | dropped | delivered | latency p50 (ms) | p99 (ms) | mean AoI (ms) "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const auto& l : channel["links"]) {
    char row[256];
    std::snprintf(
        row, sizeof row, "| %d->%d | %lu | %lu | %lu | %.1f | %.1f | %.1f |\n", l["src"].get<int>(),
        l["dst"].get<int>(), l["sent"].get<unsigned long>(),
        l["dropped_loss"].get<unsigned long>() + l["dropped_overflow"].get<unsigned long>(),
        l["delivered"].get<unsigned long>(), l["latency_p50_ms"].get<double>(),
        l["latency_p99_ms"].get<double>(), l["mean_aoi_ms"].get<double>());
    md << row;
  }
}

// Inputs the processes refused, by reason (the estimator's and the channel's files, the launcher's
// own Episode reader): nothing when every input was well-formed.
void WriteRejections(std::ostream& md, const nlohmann::json& report) {
  std::vector<std::pair<std::string, const nlohmann::json*>> by;
  if (report["metrics"].is_object() && report["metrics"].contains("rejected_inputs_by_reason"))
    by.push_back({"estimator", &report["metrics"]["rejected_inputs_by_reason"]});
  if (report["channel"].is_object() && report["channel"].contains("rejected_inputs_by_reason"))
    by.push_back({"channel", &report["channel"]["rejected_inputs_by_reason"]});
  by.push_back({"launcher", &report["launcher_rejected_by_reason"]});
  std::string text;
  for (const auto& [who, reasons] : by) {
    if (!reasons->is_object() || reasons->empty()) continue;
    text += "- " + who + ":";
    for (const auto& [reason, count] : reasons->items())
      text += " " + reason + " " + std::to_string(count.get<std::uint64_t>());
    text += "\n";
  }
  if (!text.empty()) md << "\nInputs refused, by reason:\n\n" << text << "\n";
}

void WriteFigureLinks(std::ostream& md, const std::vector<plot::ReportFigure>& figures,
                      bool traced_all) {
  if (figures.empty()) return;
  md << "\n## Figures\n\n";
  if (!traced_all)
    md << "From the trace of the first " << kReportTraceEpisodes
       << " episodes at most (`trace.csv`; `--trace FILE` keeps every episode).\n\n";
  for (const auto& f : figures) md << "![" << f.caption << "](" << f.path << ")\n\n";
}

}  // namespace

bool WriteReport(const RunRecord& run) {
  fs::create_directories(run.report);
  const auto& sc = run.scenario;
  const std::vector<plot::ReportFigure> figures = MakeFigures(run);
  nlohmann::json j;
  j["scenario"] = run.options.scenario;
  AddBuildInfo(j);
  j["env"] = world::SummarizeEnvConfig(sc.env);
  j["metrics"] = ReadJson(run.output / "metrics.json");
  j["channel"] = ReadJson(run.output / "channel.json");
  for (const Child& c : run.children)
    j["processes"].push_back(
        {{"name", c.name}, {"dds", c.dds}, {"status", DescribeStatus(c.status)},
         {"restarts", c.restarts}});
  j["failures"] = run.failures;
  j["launcher_rejected_by_reason"] = run.launcher_rejected;
  j["restarts"] = nlohmann::json::array();
  for (const auto& r : run.restarts)
    j["restarts"].push_back({{"name", r.name}, {"status", r.status}, {"at_s", r.at_s},
                             {"episode", r.episode}, {"restart", r.restart}});
  const std::vector<int> missing = MissingEpisodes(run, j["metrics"]);
  j["episodes_missing"] = missing;
  j["figures"] = nlohmann::json::array();
  for (const auto& f : figures) j["figures"].push_back(f.path);
  std::ofstream(run.report / "report.json") << j.dump(2) << "\n";
  // The scenario as run, every field with the overrides applied: a complete scenario file.
  std::ofstream(run.report / "scenario.yaml") << "# " << BuildInfoText() << "\n" << ToYamlText(sc);
  std::ofstream md(run.report / "report.md");
  md << "# datri run: " << run.options.scenario << "\n\n" << BuildInfoText() << "\n\n"
     << world::SummarizeEnvConfig(sc.env) << "\n\n";
  WriteMetricsTable(md, run, j["metrics"]);
  WriteRestarts(md, run, missing, j["metrics"]);
  WriteChannelTable(md, j["channel"]);
  WriteRejections(md, j);
  WriteFigureLinks(md, figures, !run.options.trace_csv.empty());
  for (const auto& f : run.failures) md << "\nFAILED: " << f << "\n";
  md.close();
  spdlog::info("report: {}", (run.report / "report.md").string());
  if (!figures.empty()) spdlog::info("figures: {}", (run.report / "figures").string());
  return j["metrics"].is_object();
}

}  // namespace datri::deploy
