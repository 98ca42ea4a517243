// The scenario reader end to end: TOML text -> a validated Scenario, with --set overrides and
// quantities with units. The input is the scenario's text; lines after a line "#--set" are
// KEY=VALUE overrides, as the command line passes them. Any input gives a scenario or an
// InputError (the one error bad input may raise); anything else (another exception, a crash, a
// sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = icedem::fuzz::as_text(data, size);
  const std::string_view marker = "\n#--set\n";
  const std::size_t at = in.find(marker);
  const std::string text(in.substr(0, at));
  std::vector<std::string> sets;
  if (at != std::string_view::npos) {
    std::istringstream lines{std::string(in.substr(at + marker.size()))};
    for (std::string line; std::getline(lines, line);) sets.push_back(line);
  }
  try {
    const std::vector<icedem::Override> overrides = icedem::parse_overrides(sets);
    const icedem::Scenario s = icedem::parse_scenario(text, "fuzz.toml", overrides);
    // the resolved file of a valid scenario reads back
    (void)icedem::parse_scenario(icedem::resolved_toml(s, "fuzz"), "fuzz.resolved.toml");
  } catch (const icedem::InputError&) {
  }
  return 0;
}
