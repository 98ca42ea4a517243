// The files built into the program (CMake turns them into strings, see builtin_files.cpp.in): the
// plotting scripts, run with Python, and the calibration sweep's base scenario.
#pragma once

#include <string_view>

namespace icedem {

extern const std::string_view report_script;          // src/icedem/run/report.py
extern const std::string_view sweep_plot_script;      // src/icedem/run/sweep_plot.py
extern const std::string_view bending_scenario_text;  // scenarios/three-point-bending.toml

}  // namespace icedem
