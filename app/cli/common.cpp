#include "cli/common.hpp"

#include <cmath>
#include <cstdio>
#include <map>

namespace hosm::app {

void add_law_options(CLI::App& cmd, LawOptions& o, bool allow_switched) {
  std::vector<std::string> laws{"hong", "hm", "levant", "linear", "pd"};
  if (allow_switched) laws.insert(laws.end(), {"bounded", "fixed-time"});
  cmd.add_option("--law", o.law, "control law")->check(CLI::IsMember(laws))->capture_default_str();
  cmd.add_option("--r", o.r, "order of the integrator chain")->required()->check(CLI::Range(1, kMaxOrder));
  cmd.add_option("--kappa", o.kappa, "homogeneity degree κ (hong: [-1/r,1/r], hm: [-1/r,0]; switched: the near k); "
                                     "fractions such as -1/3 are exact")->capture_default_str();
  cmd.add_option("--gains", o.gains, "l_1..l_r (levant: beta_1..beta_{r-1},alpha; linear: k_1..k_r)")
      ->required()->delimiter(',');
  cmd.add_option("--c", o.c, "c >= max p_i of the modified law")->capture_default_str();
  if (allow_switched) {
    cmd.add_option("--kappa-far", o.kappa_far, "fixed-time law: the far degree k1 in (0, 1/r]")->capture_default_str();
    cmd.add_option("--inner", o.inner, "switched laws: the near law (hong or hm)")
        ->check(CLI::IsMember({"hong", "hm"}))->capture_default_str();
    cmd.add_option("--level", o.level, "switched laws: the level A or B (default: A from the analysis, B = 1)");
  }
  cmd.add_flag("--robust", o.robust, "apply Theorem 4: u = P(ω + Q φ̄ sign ω)/γ_m");
  cmd.add_option("--gamma-m", o.gamma_m, "lower bound γ_m of the input gain")->capture_default_str();
  cmd.add_option("--gamma-M", o.gamma_M, "upper bound γ_M of the input gain (default: γ_m; Theorem 4's u does not use it)");
  cmd.add_option("--phibar", o.phibar, "bound φ̄ on the drift")->capture_default_str();
  cmd.add_option("--P", o.P, "Theorem 4's P >= 1")->capture_default_str();
  cmd.add_option("--Q", o.Q, "Theorem 4's Q >= 1")->capture_default_str();
  cmd.add_option("--tau", o.tau, "time rescaling τ (remark closing §4)")->capture_default_str();
}

double parse_number_or_fraction(const std::string& text, const std::string& option) {
  try {
    std::size_t used = 0;
    const auto slash = text.find('/');
    double v;
    if (slash == std::string::npos) {
      v = std::stod(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } else {
      std::size_t a = 0, b = 0;
      const std::string n = text.substr(0, slash), d = text.substr(slash + 1);
      const double num = std::stod(n, &a), den = std::stod(d, &b);
      if (a != n.size() || b != d.size() || den == 0.0) throw std::invalid_argument(text);
      v = num / den;
    }
    if (!std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    throw UsageError(option + ": expected a finite number or a fraction such as -1/3, got '" + text + "'");
  }
}

LawSpec to_spec(const LawOptions& o) {
  LawSpec s;
  s.type = o.law;
  s.r = o.r;
  s.kappa = parse_number_or_fraction(o.kappa, "--kappa");
  s.kappa_far = parse_number_or_fraction(o.kappa_far, "--kappa-far");
  s.gains = o.gains;
  for (std::size_t i = 0; i < o.gains.size(); ++i)
    if (!std::isfinite(o.gains[i])) throw UsageError("--gains: entry " + std::to_string(i + 1) + " is not a finite number");
  if (static_cast<int>(o.gains.size()) != o.r)
    throw UsageError("--gains: expected " + std::to_string(o.r) + " values for --r " + std::to_string(o.r) + ", got " +
                     std::to_string(o.gains.size()));
  s.c = o.c;
  s.inner = o.inner;
  if (o.level > 0.0) s.level = o.level;
  s.robust = o.robust;
  s.bounds = {o.gamma_m, o.gamma_M == 0.0 ? o.gamma_m : o.gamma_M, o.phibar};
  s.P = o.P;
  s.Q = o.Q;
  s.tau = o.tau;
  s.label = o.law;
  return s;
}

BuiltLaw build_law_cli(const LawSpec& spec) {
  static const std::map<std::string, std::string> option_of{
      {"kappa", "--kappa"}, {"kappa_far", "--kappa-far"}, {"gains", "--gains"}, {"c", "--c"},
      {"r", "--r"}, {"level", "--level"}, {"inner", "--inner"}, {"gamma_m", "--gamma-m"},
      {"gamma_M", "--gamma-M"}, {"phibar", "--phibar"}, {"P", "--P"}, {"Q", "--Q"}, {"tau", "--tau"},
      {"law", "--law"}};
  try {
    return build_law(spec);
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();
    const auto colon = msg.find(':');
    if (colon != std::string::npos) {
      auto it = option_of.find(msg.substr(0, colon));
      if (it != option_of.end()) msg = it->second + msg.substr(colon);
    }
    throw UsageError(msg);
  }
}

namespace {
CLI::Validator number_check(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& s) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(s, &used);
          if (used == s.size() && std::isfinite(v) && (v > 0 || (allow_zero && v == 0))) return "";
        } catch (const std::exception&) {
        }
        return std::string(allow_zero ? "expected a number >= 0" : "expected a positive number") + ", got '" + s + "'";
      },
      allow_zero ? "NUMBER >= 0" : "NUMBER > 0", allow_zero ? "non-negative" : "positive");
}
}  // namespace

CLI::Validator positive_number() { return number_check(false); }
CLI::Validator non_negative_number() { return number_check(true); }

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace hosm::app
