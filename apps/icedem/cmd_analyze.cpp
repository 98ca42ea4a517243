// `icedem analyze DIR`: the ice-load record of a run folder analysed again, with other analysis
// choices or against a measured record.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "icedem/analysis/load_analysis.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem::cli {

namespace fs = std::filesystem;

namespace {

struct AnalyzeOpts {
  std::string dir, reference;
  std::vector<std::string> sets;
};

int analyze_run(const AnalyzeOpts& o) {
  const Scenario s = folder_analysis_scenario(o.dir, parse_overrides(o.sets), o.reference);
  const LoadAnalysis a = analyze_run_folder(o.dir, s);
  std::cout << fmt::format(
      "{}: max {:.1f} N, {} peaks, mean peak {:.1f} N, median interval {:.3g} s, PSD maximum "
      "at {:.3g} Hz; results in {}\n",
      a.structure, a.max_force, a.stats.count, a.stats.mean, a.stats.median_interval,
      a.dominant_frequency, (fs::path(o.dir) / "analysis.json").string());
  return 0;
}

}  // namespace

void add_analyze_command(CLI::App& app, Action& run) {
  auto a = std::make_shared<AnalyzeOpts>();
  auto* an = app.add_subcommand("analyze", "Analyse the ice-load record of a run folder");
  an->add_option("DIR", a->dir, "Output folder of a run")->required();
  an->add_option("--set", a->sets, "Change an analysis choice, analysis.KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  an->add_option("--reference", a->reference,
                 "Figures of a measured record to compare with (TOML, [measured] max_force_N, "
                 "mean_peak_force_N)");
  an->callback([a, &run] { run = [a] { return analyze_run(*a); }; });
}

}  // namespace icedem::cli
