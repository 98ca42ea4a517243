// The reference-file reader (analysis.reference: a measured record's figures, TOML): the analysis
// of a fixed load record compared with the input, or an InputError naming the file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "fuzz_input.hpp"
#include "icedem/analysis/load_analysis.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/io/records.hpp"
#include "icedem/scenario/scenario.hpp"

namespace {

// 1 kHz samples of a slow sine with a few peaks
const icedem::LoadRecord& record() {
  static const icedem::LoadRecord r = [] {
    icedem::LoadRecord x;
    x.structure = "cone";
    for (int k = 0; k < 400; ++k) {
      const double t = 0.001 * k;
      x.time.push_back(t);
      x.load.push_back(50.0 + 40.0 * std::sin(2.0 * std::numbers::pi * 10.0 * t));
    }
    return x;
  }();
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static icedem::Scenario s = icedem::load_scenario(
      ICEDEM_SOURCE_DIR "/tests/data/tiny-cone.toml",
      icedem::parse_overrides({"analysis.lowpass_frequency=0", "analysis.psd_segment=0.1"}));
  s.analysis.reference = icedem::fuzz::as_file(data, size, "reference.toml");
  try {
    (void)icedem::analyze_load(record(), s);
  } catch (const icedem::InputError&) {
  }
  return 0;
}
