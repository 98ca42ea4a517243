#include "icedem/run/python.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace icedem {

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

}  // namespace icedem
