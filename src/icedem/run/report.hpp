// `icedem report`: a self-contained HTML page with plots for a run folder or an ensemble folder
// (index.html and the PNG plots, written by the built-in report.py with matplotlib). The page is
// written into a fresh folder beside the target, which replaces the target only when the report is
// complete.
#pragma once

#include <filesystem>
#include <string>

namespace icedem {

struct ReportOptions {
  std::string dir;     // the run folder (after icedem run or icedem analyze)
  std::string out;     // the report folder; "": DIR/report
  std::string python;  // the interpreter; "": choose_python's choice
  bool force = false;  // replace an existing report folder (one of index.html and PNGs only)
};

struct ReportResult {
  int status = 0;               // 0, or the script's exit status (2: bad input, > 128: a signal)
  std::filesystem::path index;  // the index.html written (when status is 0)
};

// Throws InputError for a folder without a run or analysis or an --out that cannot be
// (re)placed, std::runtime_error when the script cannot be run.
ReportResult write_report(const ReportOptions& o);

}  // namespace icedem
