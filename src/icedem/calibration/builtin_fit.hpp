// The fit files built into the program (generated from data/calibration/ by CMake).
#pragma once

#include <vector>

namespace icedem {

struct BuiltinFitText {
  const char* file;  // where it came from in the source tree
  const char* json;  // its text
};

const std::vector<BuiltinFitText>& builtin_fit_texts();

}  // namespace icedem
