// The checks of the command line's numeric options (commands.hpp): one rule for every
// floating-point option (a finite number), and bounds whose messages print the bounds as a user
// writes them.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "commands.hpp"

namespace icedem::cli {

namespace {

// The value of `text` as a double (CLI11's own conversion, which the option will use).
bool to_double(const std::string& text, double& v) { return CLI::detail::lexical_cast(text, v); }

// A validator that refuses a number unless ok(v); `what` completes "must be ...".
CLI::Validator number_check(const std::string& name, const std::string& what,
                            std::function<bool(double)> ok) {
  return {[what, ok = std::move(ok)](std::string& input) -> std::string {
            double v = 0.0;
            if (!to_double(input, v)) return fmt::format("'{}' is not a number", input);
            if (!std::isfinite(v) || !ok(v)) {
              return fmt::format("must be {}, not {}", what, input);
            }
            return {};
          },
          name};  // (the operation, the description in the help)
}

// Adds the finite check to every floating-point option of `app` and of its subcommands.
void add_finite_checks(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    if (o->get_type_name() == "FLOAT") o->check(finite_number());
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    add_finite_checks(*sub);
  }
}

}  // namespace

CLI::Validator finite_number() {
  return number_check("", "a finite number", [](double) { return true; });
}

CLI::Validator positive_number() {
  return number_check("POSITIVE", "a positive number", [](double v) { return v > 0.0; });
}

CLI::Validator non_negative_number() {
  return number_check("NONNEGATIVE", "a number of 0 or more", [](double v) { return v >= 0.0; });
}

CLI::Validator number_in(double lo, double hi) {
  return number_check(fmt::format("in [{:g}, {:g}]", lo, hi),
                      fmt::format("a number from {:g} to {:g}", lo, hi),
                      [lo, hi](double v) { return v >= lo && v <= hi; });
}

CLI::Validator fraction() {
  CLI::Validator v(
      [](std::string& input) -> std::string {
        const std::size_t slash = input.find('/');
        if (slash == std::string::npos) return {};
        double p = 0.0, q = 0.0;
        if (!to_double(input.substr(0, slash), p) || !to_double(input.substr(slash + 1), q) ||
            !(q != 0.0)) {
          return fmt::format("'{}' is not a number or a fraction such as 1/2", input);
        }
        input = fmt::format("{}", p / q);
        return {};
      },
      "");
  return v;
}

void check_every_number(CLI::App& app) { add_finite_checks(app); }

std::string failure_message(const CLI::App* /*app*/, const CLI::Error& e) {
  return fmt::format("icedem: error: {}\nRun with --help for more information.\n", e.what());
}

}  // namespace icedem::cli
