#include "report/summary.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include "analysis/certificate.hpp"
#include "hosm/analysis.hpp"
#include "hosm/hong.hpp"
#include "report/atomic_file.hpp"

namespace hosm::app {

using nlohmann::json;

json json_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

namespace {

json vec(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(json_or_null(x));
  return a;
}

json opt_num(const std::optional<double>& x) { return x ? json_or_null(*x) : json(nullptr); }

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

json claim(const std::string& text, const std::string& source, json expected, json measured, json holds,
           const std::string& note = "") {
  json c;
  c["claim"] = text;
  c["source"] = source;
  c["expected"] = std::move(expected);
  c["measured"] = std::move(measured);
  c["holds"] = std::move(holds);
  if (!note.empty()) c["note"] = note;
  return c;
}

double max_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

constexpr double kLimitRtol = 0.10;  // "|u| → limit": the late window is within 10 % of the limit

}  // namespace

FixedTimeEstimate estimate_fixed_time_bound(const LawSpec& spec, int samples) {
  FixedTimeEstimate ft;
  if (spec.type != "fixed-time") {
    ft.reason = "not a fixed-time law";
    return ft;
  }
  try {
    LevelSetOptions lo;
    lo.samples = samples;
    std::vector<double> z0(static_cast<std::size_t>(spec.r), 0.0);  // the §4.2 bound is uniform in z0
    z0[0] = 1.0;
    const Certificate c = certify_law(spec, z0, lo);
    auto num = [&](const json& j, const char* k) {
      return j.contains(k) && j[k].is_number() ? j[k].get<double>() : std::nan("");
    };
    ft.available = c.certified;
    ft.reason = c.reason;
    ft.B = spec.level.value_or(1.0);
    ft.T_u = num(c.details, "T_u");
    ft.T_f = num(c.details, "T_f");
    ft.E = num(c.details, "E");
    if (c.details.contains("far")) ft.C1 = num(c.details["far"], "C");
    if (c.details.contains("near")) ft.C2 = num(c.details["near"], "C");
  } catch (const std::exception& e) {
    ft.reason = std::string("analysis failed: ") + e.what();
  }
  return ft;
}

json paper_claims(const ChainScenario& sc, const ChainRunResult& res, const std::optional<FixedTimeEstimate>& ft) {
  json out = json::array();
  const LawSpec& L = sc.law;
  const int r = sc.plant.r;
  const double lr = L.gains.empty() ? NAN : L.gains.back();
  const double gm = sc.bounds.gamma_m, pb = sc.bounds.phibar;
  const bool minus_1_over_r = std::fabs(L.kappa + 1.0 / r) < 1e-12;
  const bool hong_like = L.type == "hong" || L.type == "hm";
  const std::string band = "|z_i| < " + fmt(sc.sim.threshold);
  json settle_meas = {{"converged", res.converged}, {"settling_time", opt_num(res.settling_time)},
                      {"final_max_abs_z", max_of(res.final_z)}};

  if (!L.robust && (hong_like || L.type == "bounded" || L.type == "fixed-time" || L.type == "levant")) {
    out.push_back(claim("the nominal law stabilises the pure chain only; the perturbed chain needs robust: true",
                        "Theorem 4", nullptr, settle_meas, nullptr));
  }
  if (hong_like && L.kappa > 0) {
    json m = settle_meas;
    m["best_max_abs_z"] = res.best_max_abs_z;
    m["late_max_abs_z"] = vec(res.late_max_abs_z);
    out.push_back(claim("kappa > 0: fast convergence to a neighbourhood of zero by an unbounded controller, "
                        "then asymptotic convergence (no finite-time claim)",
                        "Section 5, Figure 1", nullptr, m, nullptr,
                        "qualitative claim; the measurement says whether and when the run entered " + band));
  } else if (hong_like || L.type == "bounded" || L.type == "fixed-time" || L.type == "levant") {
    out.push_back(claim("finite-time convergence to z = 0 (measured as entering " + band + " and staying)",
                        L.type == "bounded" ? "Theorem of Section 4.1" :
                        L.type == "fixed-time" ? "Theorem of Section 4.2" : "Theorems 2/3 with Theorem 4",
                        true, settle_meas, res.converged));
  }
  if (L.robust && hong_like && minus_1_over_r) {
    const double M = L.P * (lr + L.Q * pb) / gm;
    const bool holds = std::fabs(res.max_abs_u - M) <= 1e-9 * M && std::fabs(res.min_abs_u - M) <= 1e-9 * M;
    out.push_back(claim("kappa = -1/r: bounded control, |u| = P (l_r + Q phibar)/gamma_m at every update with omega != 0",
                        "Section 4, eq. (toto0)", M,
                        {{"min_nonzero_abs_u", res.min_abs_u}, {"max_abs_u", res.max_abs_u}}, holds));
  }
  if (L.robust && hong_like && L.kappa < 0 && !minus_1_over_r) {
    const double M = L.P * L.Q * pb / gm;
    const bool holds = res.converged && std::fabs(res.late_max_abs_u - M) <= kLimitRtol * M;
    out.push_back(claim("-1/r < kappa < 0: |u| -> P Q phibar/gamma_m (the minimal discontinuity) as z -> 0; "
                        "the control is unbounded away from the origin",
                        "Section 5, Figure 2; Remark after Theorem 4", M,
                        {{"late_max_abs_u", res.late_max_abs_u}, {"late_mean_abs_u", res.late_mean_abs_u},
                         {"max_abs_u", res.max_abs_u}, {"late_from", res.late_from}},
                        holds, "holds when the late-window max |u| is within 10 % of the limit"));
  }
  if (L.robust && L.type == "bounded") {
    const double Mmin = L.P * L.Q * pb / gm, Mmax = L.P * (lr + L.Q * pb) / gm;
    out.push_back(claim("|u| <= M_min + l_r/gamma_m everywhere", "Theorem of Section 4.1", Mmax,
                        {{"max_abs_u", res.max_abs_u}}, res.max_abs_u <= Mmax * (1 + 1e-9)));
    out.push_back(claim("|u| -> M_min = phibar/gamma_m as z -> 0 (minimal discontinuity at the origin)",
                        "Theorem of Section 4.1", Mmin,
                        {{"late_max_abs_u", res.late_max_abs_u}, {"late_mean_abs_u", res.late_mean_abs_u},
                         {"late_from", res.late_from}},
                        res.converged && std::fabs(res.late_max_abs_u - Mmin) <= kLimitRtol * Mmin,
                        "holds when the late-window max |u| is within 10 % of the limit; the excess is the "
                        "inner law's residual |omega| at the sampled-control accuracy"));
  }
  if (L.type == "fixed-time") {
    if (ft && ft->available) {
      const bool holds = res.settling_time.has_value() && *res.settling_time <= ft->total();
      out.push_back(claim("fixed-time convergence, T <= T_u + T_f for every initial condition",
                          "Theorem of Section 4.2", ft->total(),
                          {{"settling_time", opt_num(res.settling_time)}, {"T_u", ft->T_u}, {"T_f", ft->T_f},
                           {"E", ft->E}, {"B", ft->B}, {"C1", ft->C1}, {"C2", ft->C2}},
                          holds, ft->reason));
    } else {
      out.push_back(claim("fixed-time convergence, T <= T_u + T_f for every initial condition",
                          "Theorem of Section 4.2", nullptr, {{"settling_time", opt_num(res.settling_time)}}, nullptr,
                          "bound unavailable: " + (ft ? ft->reason : std::string("not computed (--no-analysis)"))));
    }
    out.push_back(claim("convergence time never exceeds 8.5 s, for any initial condition", "Section 5, Figure 6",
                        kPaperFixedTimeBound, {{"settling_time", opt_num(res.settling_time)}},
                        res.settling_time.has_value() && *res.settling_time <= kPaperFixedTimeBound,
                        "one initial condition here; `hosm sweep` checks many"));
  }
  return out;
}

json expectation_checks(const ChainScenario& sc, const ChainRunResult& res) {
  json out = json::array();
  const ChainExpect& e = sc.expect;
  if (e.converged)
    out.push_back(claim("converged", "scenario expect.converged", *e.converged, res.converged, res.converged == *e.converged));
  if (e.settling_time_max)
    out.push_back(claim("settling_time <= expect.settling_time_max", "scenario", *e.settling_time_max,
                        opt_num(res.settling_time),
                        res.settling_time.has_value() && *res.settling_time <= *e.settling_time_max));
  if (e.max_abs_u_max)
    out.push_back(claim("max |u| <= expect.max_abs_u_max", "scenario", *e.max_abs_u_max, res.max_abs_u,
                        res.max_abs_u <= *e.max_abs_u_max * (1 + 1e-12)));
  if (e.abs_u) {
    const double M = *e.abs_u;
    out.push_back(claim("|u| = expect.abs_u at every nonzero update", "scenario", M,
                        {{"min_nonzero_abs_u", res.min_abs_u}, {"max_abs_u", res.max_abs_u}},
                        std::fabs(res.max_abs_u - M) <= 1e-9 * M && std::fabs(res.min_abs_u - M) <= 1e-9 * M));
  }
  if (e.late_abs_u) {
    const double M = *e.late_abs_u;
    out.push_back(claim("late-window max |u| = expect.late_abs_u within late_abs_u_rtol", "scenario", M,
                        {{"late_max_abs_u", res.late_max_abs_u}, {"rtol", e.late_abs_u_rtol}},
                        std::fabs(res.late_max_abs_u - M) <= e.late_abs_u_rtol * std::fabs(M)));
  }
  return out;
}

json run_summary(const ChainScenario& sc, const BuiltLaw& law, const ChainRunResult& res,
                 const std::optional<FixedTimeEstimate>& ft) {
  json j;
  j["scenario"] = sc.name;
  j["file"] = sc.file;
  if (!sc.description.empty()) j["description"] = sc.description;
  if (!sc.paper.empty()) j["paper"] = sc.paper;
  j["plant"] = {{"type", "chain"},
                {"r", sc.plant.r},
                {"phi", sc.plant.phi.describe()},
                {"gamma", sc.plant.gamma.describe()},
                {"bounds", {{"gamma_m", sc.bounds.gamma_m}, {"gamma_M", sc.bounds.gamma_M}, {"phibar", sc.bounds.phibar}}}};
  j["z0"] = vec(sc.z0);
  j["law"] = {{"type", sc.law.type}, {"description", law.law ? law.law->describe() : law.description},
              {"kappa", sc.law.kappa}, {"gains", vec(sc.law.gains)}, {"robust", sc.law.robust}};
  if (sc.law.type == "fixed-time") j["law"]["kappa_far"] = sc.law.kappa_far;
  if (law.level) j["law"]["level"] = *law.level;
  const PeriodRule& p = sc.sim.period;
  json period = {{"base", p.base}, {"adaptive", p.adaptive}};
  if (p.adaptive) {
    period["rule"] = "h = clamp(base * N(z)^(-kappa) / tau, min, max), N(z) = max_i |z_i|^(1/p_i), p_i = 1 + (i-1) kappa "
                     "of the active branch";
    period["min"] = p.min_period;
    period["max"] = p.max_period;
    period["kappa_far"] = p.kappa[0];
    period["kappa_near"] = p.kappa[1];
  }
  period["min_used"] = res.min_period_used;
  period["max_used"] = res.max_period_used;
  j["sim"] = {{"duration", sc.sim.duration}, {"control_period", period}, {"threshold", sc.sim.threshold},
              {"state_limit", sc.sim.state_limit}, {"stop_after_settled", sc.sim.stop_after_settled},
              {"integration", "exact for the chain with the control held (zero-order hold); phi, gamma by their "
                              "quadratic interpolant at 3 Gauss nodes per piece, pieces cut at signal jumps"}};
  j["status"] = to_string(res.status);
  if (!res.message.empty()) j["message"] = res.message;
  j["diverged"] = res.status == RunStatus::diverged;
  j["converged"] = res.converged;
  // From the recorded data (trajectory.hpp's settling_time); the recording keeps the last
  // sampling instant outside the band and the next one, so it equals the value checked at
  // every control update, which is given too.
  const std::optional<double> from_data =
      res.trajectory.samples.empty() ? res.settling_time : settling_time(res.trajectory, sc.sim.threshold);
  j["settling_time"] = opt_num(from_data);
  j["settling_time_every_update"] = opt_num(res.settling_time);
  j["threshold"] = sc.sim.threshold;
  j["max_abs_u"] = res.max_abs_u;
  j["min_nonzero_abs_u"] = res.min_abs_u;
  j["final_abs_u"] = json_or_null(res.final_abs_u);
  j["late_window"] = {{"from", res.late_from},
                      {"to", res.sim_time},
                      {"max_abs_u", res.late_max_abs_u},
                      {"mean_abs_u", res.late_mean_abs_u},
                      {"max_abs_z", vec(res.late_max_abs_z)}};
  j["final_z"] = vec(res.final_z);
  j["best_max_abs_z"] = json_or_null(res.best_max_abs_z);
  j["sim_time"] = res.sim_time;
  j["wall_time"] = res.wall_time;
  j["steps"] = res.steps;
  if (law_is_switched(sc.law)) {
    json sw = json::array();
    const std::size_t cap = 200;
    for (std::size_t k = 0; k < res.switches.size() && k < cap; ++k)
      sw.push_back({{"t", res.switches[k].first},
                    {"active", res.switches[k].second == 0 ? "far" : "near"}});
    j["active_law"] = {{"branches", {{"0", "far/outer law"}, {"1", "near/inner law"}}},
                       {"initial", res.trajectory.samples.empty() ? json(nullptr)
                                                                  : json(res.trajectory.samples.front().active)},
                       {"switch_count", res.switches.size()},
                       {"switches", sw}};
    if (res.switches.size() > cap) j["active_law"]["switches_truncated"] = true;
  }
  j["claims"] = paper_claims(sc, res, ft);
  j["expectations"] = expectation_checks(sc, res);
  bool all = true;
  for (const auto& e : j["expectations"]) all = all && e["holds"].get<bool>();
  j["expectations_hold"] = all;
  if (!sc.warnings.empty()) j["warnings"] = sc.warnings;
  return j;
}

void write_json(const std::filesystem::path& path, const json& j) {
  write_atomically(path, [&](std::ostream& o) { o << j.dump(2) << '\n'; });
}

}  // namespace hosm::app
