// `icedem report DIR`: a self-contained HTML page with plots for a run folder. The plotting is
// done by a Python script (matplotlib, numpy) built into the program: see report.py.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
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

}  // namespace

// The interpreter: --python, then $ICEDEM_PYTHON, then the system's (Debian installs
// matplotlib and numpy for /usr/bin/python3), then python3 from PATH.
std::string choose_python(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("ICEDEM_PYTHON"); env != nullptr && *env != '\0') return env;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

namespace {
volatile std::sig_atomic_t child_pid = 0;
extern "C" void forward_signal(int sig) {
  if (child_pid > 0) ::kill(static_cast<pid_t>(child_pid), sig);
}

}  // namespace

int run_script(const std::string& python, std::string_view script,
               const std::vector<std::string>& args) {
  int fd[2];
  if (::pipe(fd) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  struct sigaction forward {
  }, old_int{}, old_term{}, ignore{}, old_pipe{};
  forward.sa_handler = forward_signal;
  ::sigemptyset(&forward.sa_mask);
  ignore.sa_handler = SIG_IGN;
  ::sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGINT, &forward, &old_int);
  ::sigaction(SIGTERM, &forward, &old_term);
  ::sigaction(SIGPIPE, &ignore, &old_pipe);  // an interpreter that exits early: EPIPE, not death
  const auto restore = [&] {
    ::sigaction(SIGINT, &old_int, nullptr);
    ::sigaction(SIGTERM, &old_term, nullptr);
    ::sigaction(SIGPIPE, &old_pipe, nullptr);
    child_pid = 0;
  };
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fd[0]);
    ::close(fd[1]);
    restore();
    throw std::runtime_error(fmt::format("fork: {}", std::strerror(err)));
  }
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    ::dup2(fd[0], STDIN_FILENO);
    ::close(fd[0]);
    ::close(fd[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(python.c_str()));
    argv.push_back(const_cast<char*>("-"));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execvp(python.c_str(), argv.data());
    const std::string msg = fmt::format(
        "icedem: error: cannot start {}: {} (choose the interpreter with --python or "
        "ICEDEM_PYTHON)\n",
        python, std::strerror(errno));
    (void)!::write(STDERR_FILENO, msg.data(), msg.size());
    ::_exit(127);
  }
  child_pid = pid;
  ::close(fd[0]);
  std::string_view rest = script;
  while (!rest.empty()) {
    const ssize_t n = ::write(fd[1], rest.data(), rest.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the interpreter is gone: its exit status says why
    rest.remove_prefix(static_cast<std::size_t>(n));
  }
  ::close(fd[1]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      const int err = errno;
      restore();
      throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(err)));
    }
  }
  restore();
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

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
  if (rc != 0) return rc == exit_bad_input || rc > 128 ? rc : 1;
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
