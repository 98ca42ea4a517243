// `icedem report DIR`: a self-contained HTML page with plots for a run folder (run/report.hpp;
// the plotting is done by the built-in Python script report.py with matplotlib and numpy).
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "icedem/run/report.hpp"

namespace icedem::cli {

void add_report_command(CLI::App& app, Action& run) {
  auto o = std::make_shared<ReportOptions>();
  auto* cmd = app.add_subcommand(
      "report", "Write an HTML report with plots for a run folder (needs Python with matplotlib)");
  cmd->add_option("DIR", o->dir, "Run folder (after icedem run or icedem analyze)")->required();
  cmd->add_option("--out", o->out, "Report folder (default: DIR/report)");
  cmd->add_option("--python", o->python,
                  "Python interpreter with matplotlib and numpy (default: $ICEDEM_PYTHON, else "
                  "/usr/bin/python3, else python3)");
  cmd->add_flag("--force", o->force, "Replace an existing report folder");
  cmd->callback([o, &run] {
    run = [o] {
      const ReportResult r = write_report(*o);
      if (r.status != 0) return r.status == exit_bad_input || r.status > 128 ? r.status : 1;
      std::cout << fmt::format("report: {}\n", r.index.string());
      return 0;
    };
  });
}

}  // namespace icedem::cli
