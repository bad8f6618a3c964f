#pragma once
// Options shared by the subcommands that describe a law on the command line (eval, analyze),
// and the error conventions: one line on stderr naming the option, exit code 2.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "laws/law_spec.hpp"

namespace hosm::app {

/// An error the user made on the command line. main() prints it and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LawOptions {
  std::string law = "hong";
  int r = 0;
  std::string kappa = "0";  // a number or a fraction such as -1/3
  std::string kappa_far = "0.25";
  std::vector<double> gains;
  double c = 1.0;
  std::string inner = "hm";
  double level = 0.0;  // 0 = compute
  bool robust = false;
  double gamma_m = 1.0, gamma_M = 0.0 /* 0: same as gamma_m */, phibar = 0.0, P = 1.0, Q = 1.0, tau = 1.0;
};

/// Adds --law --r --kappa --kappa-far --gains --c --inner --level --robust --gamma-m
/// --gamma-M --phibar --P --Q --tau to a subcommand.
void add_law_options(CLI::App& cmd, LawOptions& o, bool allow_switched = true);

/// Validates the options and turns them into a LawSpec; throws UsageError naming the option.
[[nodiscard]] LawSpec to_spec(const LawOptions& o);

/// build_law() with library messages ("kappa: ...") rewritten to name the option ("--kappa: ...").
[[nodiscard]] BuiltLaw build_law_cli(const LawSpec& spec);

/// Parses "a/b" or a plain number; throws UsageError naming `option`.
[[nodiscard]] double parse_number_or_fraction(const std::string& text, const std::string& option);

/// CLI11 validators for numbers that say what is expected ("expected a positive number, got 'x'")
/// instead of printing the whole double range.
[[nodiscard]] CLI::Validator positive_number();
[[nodiscard]] CLI::Validator non_negative_number();

/// A number with 17 significant digits as JSON (NaN/inf become null).
[[nodiscard]] std::string json_number(double x);

}  // namespace hosm::app
