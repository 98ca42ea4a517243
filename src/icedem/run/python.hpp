// Running a Python script built into the program (the report's and the sweep's plots).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace icedem {

// The Python interpreter for plots: `given`, then $ICEDEM_PYTHON, then /usr/bin/python3 (where
// Debian installs matplotlib and numpy), then python3 from PATH.
std::string choose_python(const std::string& given);

// Runs `python - args...` with the script on its standard input; returns its exit status, or
// 128 + the signal that ended it. SIGINT and SIGTERM reach the interpreter, which ends; the
// caller then cleans up.
int run_script(const std::string& python, std::string_view script,
               const std::vector<std::string>& args);

}  // namespace icedem
