// The files built into the program (CMake turns them into strings, see builtin_files.cpp.in): the
// plotting scripts, run with Python, the calibration sweep's base scenario and the HSVA case.
#pragma once

#include <string_view>

namespace icedem {

extern const std::string_view report_script;          // src/icedem/run/report.py
extern const std::string_view sweep_plot_script;      // src/icedem/run/sweep_plot.py
extern const std::string_view bending_scenario_text;  // scenarios/three-point-bending.toml
extern const std::string_view hsva_scenario_text;     // scenarios/hsva-1010.toml

}  // namespace icedem
