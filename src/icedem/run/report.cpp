#include "icedem/run/report.hpp"

#include <fmt/format.h>
#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "icedem/io/input_error.hpp"
#include "icedem/run/builtin_files.hpp"
#include "icedem/run/python.hpp"

namespace icedem {

namespace fs = std::filesystem;

namespace {

// What a report folder holds: index.html and the PNG plots. --force replaces nothing else.
bool is_report_folder(const fs::path& dir) {
  if (!fs::is_directory(dir) || !fs::exists(dir / "index.html")) return false;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const fs::path name = e.path().filename();
    if (!e.is_regular_file()) return false;
    if (name != "index.html" && name.extension() != ".png") return false;
  }
  return true;
}

// Removes a folder when it goes out of scope, unless released.
class RemoveOnExit {
 public:
  explicit RemoveOnExit(fs::path p) : path_(std::move(p)) {}
  ~RemoveOnExit() {
    if (path_.empty()) return;
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  RemoveOnExit(const RemoveOnExit&) = delete;
  RemoveOnExit& operator=(const RemoveOnExit&) = delete;
  void release() { path_.clear(); }

 private:
  fs::path path_;
};

}  // namespace

ReportResult write_report(const ReportOptions& o) {
  const fs::path dir = o.dir;
  const bool ensemble = fs::exists(dir / "ensemble.json");  // an ensemble folder
  for (const char* needed : {"scenario.resolved.toml", "summary.json"}) {
    if (!ensemble && !fs::exists(dir / needed)) {
      throw InputError("", 0, "DIR", fmt::format("'{}' holds no run (no {})", o.dir, needed));
    }
  }
  if (ensemble && (!fs::exists(dir / "runs.csv") || !fs::exists(dir / "pooled-peaks.csv"))) {
    throw InputError("", 0, "DIR",
                     fmt::format("'{}' holds an ensemble without its statistics (no runs.csv "
                                 "and pooled-peaks.csv): continue it with `icedem ensemble "
                                 "--resume --out {}`",
                                 o.dir, o.dir));
  }
  if (!ensemble && (!fs::exists(dir / "analysis.json") || !fs::exists(dir / "load.csv"))) {
    throw InputError("", 0, "DIR",
                     fmt::format("'{}' holds no load analysis (no analysis.json and load.csv): "
                                 "run `icedem analyze {}` first",
                                 o.dir, o.dir));
  }
  // "rep/" and "rep" are the same folder; "." and ".." name none to write into
  fs::path out = (o.out.empty() ? dir / "report" : fs::path(o.out)).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  if (out.empty() || out.filename() == "." || out.filename() == "..") {
    throw InputError("", 0, "--out", fmt::format("'{}' does not name a new folder", o.out));
  }
  if (fs::exists(out)) {
    if (!o.force) {
      throw InputError("", 0, "--out",
                       fmt::format("'{}' exists; --force replaces it", out.string()));
    }
    if (!is_report_folder(out)) {
      throw InputError("", 0, "--out",
                       fmt::format("'{}' is not a report folder (it holds more than index.html "
                                   "and PNG plots): not replaced",
                                   out.string()));
    }
  }
  // the script writes into a fresh folder beside the target, which replaces the target only
  // when the report is complete; the old report is moved aside until then
  std::string tmpl = out.string() + ".XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw std::runtime_error(
        fmt::format("cannot create a folder beside '{}': {}", out.string(), std::strerror(errno)));
  }
  const fs::path tmp = tmpl;
  RemoveOnExit cleanup(tmp);
  const int rc = run_script(choose_python(o.python), report_script, {dir.string(), tmp.string()});
  if (rc != 0) return {rc, {}};
  if (!fs::exists(tmp / "index.html")) {
    throw std::runtime_error("the report script ended without writing index.html");
  }
  fs::permissions(tmp, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec);
  if (fs::exists(out)) {
    const fs::path old = tmp.string() + ".old";
    fs::rename(out, old);
    RemoveOnExit drop_old(old);
    try {
      fs::rename(tmp, out);
    } catch (...) {
      fs::rename(old, out);  // put the old report back
      drop_old.release();
      throw;
    }
  } else {
    fs::rename(tmp, out);
  }
  cleanup.release();
  return {0, out / "index.html"};
}

}  // namespace icedem
