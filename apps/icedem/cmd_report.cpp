// `icedem report DIR`: a self-contained HTML page with plots for a run folder. The plotting is
// done by a Python script (matplotlib, numpy) built into the program: see report.py.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "commands.hpp"
#include "icedem/io/input_error.hpp"

namespace icedem::cli {

extern const std::string_view report_script;  // generated from report.py

namespace fs = std::filesystem;

namespace {

struct ReportOpts {
  std::string dir, out, python;
  bool force = false;
};

// The interpreter: --python, then $ICEDEM_PYTHON, then the system's (Debian installs
// matplotlib and numpy for /usr/bin/python3), then python3 from PATH.
std::string choose_python(const ReportOpts& o) {
  if (!o.python.empty()) return o.python;
  if (const char* env = std::getenv("ICEDEM_PYTHON"); env != nullptr && *env != '\0') return env;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

// Runs `python - args...` with the script on its standard input; returns its exit status.
int run_script(const std::string& python, const std::vector<std::string>& args) {
  int fd[2];
  if (::pipe(fd) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {
    ::dup2(fd[0], STDIN_FILENO);
    ::close(fd[0]);
    ::close(fd[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(python.c_str()));
    argv.push_back(const_cast<char*>("-"));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execvp(python.c_str(), argv.data());
    std::cerr << fmt::format(
        "icedem: error: cannot start {}: {} (choose the interpreter with "
        "--python or ICEDEM_PYTHON)\n",
        python, std::strerror(errno));
    ::_exit(127);
  }
  ::close(fd[0]);
  std::string_view rest = report_script;
  while (!rest.empty()) {
    const ssize_t n = ::write(fd[1], rest.data(), rest.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the interpreter is gone: its exit status says why
    rest.remove_prefix(static_cast<std::size_t>(n));
  }
  ::close(fd[1]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(errno)));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int make_report(const ReportOpts& o) {
  const fs::path dir = o.dir;
  for (const char* needed : {"scenario.resolved.toml", "summary.json"}) {
    if (!fs::exists(dir / needed)) {
      throw InputError("", 0, "DIR", fmt::format("'{}' holds no run (no {})", o.dir, needed));
    }
  }
  if (!fs::exists(dir / "analysis.json") || !fs::exists(dir / "load.csv")) {
    throw InputError("", 0, "DIR",
                     fmt::format("'{}' holds no load analysis (no analysis.json and load.csv): "
                                 "run `icedem analyze {}` first",
                                 o.dir, o.dir));
  }
  const fs::path out = o.out.empty() ? dir / "report" : fs::path(o.out);
  if (fs::exists(out)) {
    if (!o.force) {
      throw InputError("", 0, "--out",
                       fmt::format("'{}' exists; --force replaces it", out.string()));
    }
    if (!fs::is_directory(out) || !fs::exists(out / "index.html")) {
      throw InputError(
          "", 0, "--out",
          fmt::format("'{}' is not a report folder (no index.html): not replaced", out.string()));
    }
  }
  // the script writes into a fresh folder beside the target, which replaces the target only
  // when the report is complete
  std::string tmpl = out.string() + ".XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw std::runtime_error(
        fmt::format("cannot create a folder beside '{}': {}", out.string(), std::strerror(errno)));
  }
  const fs::path tmp = tmpl;
  const int rc = run_script(choose_python(o), {dir.string(), tmp.string()});
  if (rc != 0) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    return rc == exit_bad_input ? exit_bad_input : 1;
  }
  if (fs::exists(out)) fs::remove_all(out);
  fs::rename(tmp, out);
  fs::permissions(out, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec);
  std::cout << fmt::format("report: {}\n", (out / "index.html").string());
  return 0;
}

}  // namespace

void add_report_command(CLI::App& app, Action& run) {
  auto o = std::make_shared<ReportOpts>();
  auto* cmd = app.add_subcommand(
      "report", "Write an HTML report with plots for a run folder (needs Python with matplotlib)");
  cmd->add_option("DIR", o->dir, "Run folder (after icedem run or icedem analyze)")->required();
  cmd->add_option("--out", o->out, "Report folder (default: DIR/report)");
  cmd->add_option("--python", o->python,
                  "Python interpreter with matplotlib and numpy (default: $ICEDEM_PYTHON, else "
                  "/usr/bin/python3, else python3)");
  cmd->add_flag("--force", o->force, "Replace an existing report folder");
  cmd->callback([o, &run] { run = [o] { return make_report(*o); }; });
}

}  // namespace icedem::cli
