#include "sim/chain.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hosm::app {

namespace {

constexpr int kMax = kMaxOrder;
constexpr double kInf = std::numeric_limits<double>::infinity();

// 1/k! for k = 0..kMax+2.
struct InvFactorial {
  std::array<double, kMax + 3> v{};
  constexpr InvFactorial() {
    v[0] = 1.0;
    for (int k = 1; k < kMax + 3; ++k) v[static_cast<std::size_t>(k)] = v[static_cast<std::size_t>(k - 1)] / k;
  }
};
constexpr InvFactorial kInvFact{};

// The 3 Gauss–Legendre nodes on [0, 1] and the matrix mapping the node values to the
// monomial coefficients of the quadratic interpolant f(x) = c0 + c1 x + c2 x².
struct Gauss3 {
  double x[3];
  double inv[3][3];
  Gauss3() {
    const double d = std::sqrt(15.0) / 10.0;
    x[0] = 0.5 - d;
    x[1] = 0.5;
    x[2] = 0.5 + d;
    // Vandermonde V[j][m] = x_j^m; invert by Gauss–Jordan (3×3, done once).
    double a[3][6];
    for (int j = 0; j < 3; ++j) {
      a[j][0] = 1.0;
      a[j][1] = x[j];
      a[j][2] = x[j] * x[j];
      for (int k = 0; k < 3; ++k) a[j][3 + k] = (j == k) ? 1.0 : 0.0;
    }
    for (int c = 0; c < 3; ++c) {
      int piv = c;
      for (int j = c + 1; j < 3; ++j)
        if (std::fabs(a[j][c]) > std::fabs(a[piv][c])) piv = j;
      for (int k = 0; k < 6; ++k) std::swap(a[c][k], a[piv][k]);
      const double p = a[c][c];
      for (int k = 0; k < 6; ++k) a[c][k] /= p;
      for (int j = 0; j < 3; ++j)
        if (j != c) {
          const double f = a[j][c];
          for (int k = 0; k < 6; ++k) a[j][k] -= f * a[c][k];
        }
    }
    for (int m = 0; m < 3; ++m)
      for (int j = 0; j < 3; ++j) inv[m][j] = a[m][3 + j];
  }
};
const Gauss3& gauss3() {
  static const Gauss3 g;
  return g;
}

// One piece [t, t+tau] on which φ and γ are smooth.
void propagate_piece(double* z, int r, double t, double tau, double u, Signal& phi, Signal& gamma,
                     bool constant_forcing) {
  double c0, c1 = 0.0, c2 = 0.0;
  if (constant_forcing) {
    c0 = phi(t) + gamma(t) * u;
  } else {
    const Gauss3& g = gauss3();
    double p[3], q[3], f[3];
    const double half = (g.x[1] - g.x[0]) * tau;  // nodes t + τ/2 ∓ half, t + τ/2
    phi.eval3(t + 0.5 * tau, half, p);
    gamma.eval3(t + 0.5 * tau, half, q);
    for (int j = 0; j < 3; ++j) f[j] = p[j] + q[j] * u;
    c0 = g.inv[0][0] * f[0] + g.inv[0][1] * f[1] + g.inv[0][2] * f[2];
    c1 = g.inv[1][0] * f[0] + g.inv[1][1] * f[1] + g.inv[1][2] * f[2];
    c2 = g.inv[2][0] * f[0] + g.inv[2][1] * f[1] + g.inv[2][2] * f[2];
  }
  // tp[k] = τ^k / k!
  double tp[kMax + 1];
  tp[0] = 1.0;
  double tk = 1.0;
  for (int k = 1; k <= r; ++k) {
    tk *= tau;
    tp[k] = tk * kInvFact.v[static_cast<std::size_t>(k)];
  }
  double out[kMax];
  for (int i = 0; i < r; ++i) {
    double acc = 0.0;
    for (int j = r - 1; j >= i; --j) acc += z[j] * tp[j - i];
    const int m = r - i;  // order of the iterated integral feeding z_i
    // I_m = τ^m (c0/m! + c1/(m+1)! + 2 c2/(m+2)!)
    const double tm = tp[m] / kInvFact.v[static_cast<std::size_t>(m)];  // τ^m
    const double Im = tm * (c0 * kInvFact.v[static_cast<std::size_t>(m)] +
                            c1 * kInvFact.v[static_cast<std::size_t>(m + 1)] +
                            2.0 * c2 * kInvFact.v[static_cast<std::size_t>(m + 2)]);
    out[i] = acc + Im;
  }
  for (int i = 0; i < r; ++i) z[i] = out[i];
}

bool is_constant(const SignalSpec& s) {
  if (s.kind == SignalSpec::Kind::constant) return true;
  if (s.kind == SignalSpec::Kind::sum)
    return std::all_of(s.terms.begin(), s.terms.end(), [](const SignalSpec& t) { return is_constant(t); });
  if (s.kind == SignalSpec::Kind::sine || s.kind == SignalSpec::Kind::cosine) return s.amplitude == 0.0 || s.omega == 0.0;
  return false;
}

void propagate(double* z, int r, double t, double h, double u, Signal& phi, Signal& gamma, bool constant_forcing) {
  const double t_end = t + h;
  if (phi.smooth() && gamma.smooth()) {
    propagate_piece(z, r, t, h, u, phi, gamma, constant_forcing);
    return;
  }
  while (t < t_end) {
    const double b = std::min(phi.next_break(t), gamma.next_break(t));
    const double t_next = std::min(b, t_end);
    propagate_piece(z, r, t, t_next - t, u, phi, gamma, false);
    t = t_next;
  }
}

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::completed: return "completed";
    case RunStatus::settled_early: return "settled-early";
    case RunStatus::diverged: return "diverged";
  }
  return "?";
}

double PeriodRule::homogeneous_size(State z, double kappa) noexcept {
  double n = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double a = std::fabs(z[i]);
    if (a == 0.0) continue;
    const double p = 1.0 + static_cast<double>(i) * kappa;
    n = std::max(n, p == 1.0 ? a : std::pow(a, 1.0 / p));
  }
  return n;
}

double PeriodRule::period(State z, int branch) const noexcept {
  double h = base / time_scale;
  if (adaptive) {
    const double k = kappa[branch == 1 ? 1 : 0];
    if (k != 0.0) {
      const double n = homogeneous_size(z, k);
      if (n == 0.0)
        h = k < 0 ? min_period : max_period;
      else
        h *= std::pow(n, -k);
    }
    h = std::clamp(h, min_period, max_period);
  }
  return h;
}

void propagate_hold(std::span<double> z, double t, double h, double u, Signal& phi, Signal& gamma) {
  if (z.empty() || z.size() > static_cast<std::size_t>(kMax)) throw std::invalid_argument("propagate_hold: bad order");
  const bool cf = is_constant(phi.spec()) && is_constant(gamma.spec());
  propagate(z.data(), static_cast<int>(z.size()), t, h, u, phi, gamma, cf);
}

ChainRunResult simulate_chain(const Law& law, const ChainPlant& plant, std::span<const double> z0,
                              const ChainSimOptions& opt) {
  const int r = plant.r;
  if (r < 1 || r > kMax) throw std::invalid_argument("chain order r must be in 1.." + std::to_string(kMax));
  if (static_cast<int>(z0.size()) != r) throw std::invalid_argument("z0 has " + std::to_string(z0.size()) +
                                                                    " entries, the chain order is " + std::to_string(r));
  if (law.order() != r) throw std::invalid_argument("the law is for order " + std::to_string(law.order()) +
                                                    ", the chain has order " + std::to_string(r));
  if (!(opt.duration > 0)) throw std::invalid_argument("duration must be > 0");
  if (!(opt.period.base > 0)) throw std::invalid_argument("control period must be > 0");
  if (opt.period.adaptive && !(opt.period.min_period > 0 && opt.period.min_period <= opt.period.max_period))
    throw std::invalid_argument("adaptive period needs 0 < min_period ≤ max_period");

  const auto wall0 = std::chrono::steady_clock::now();
  ChainRunResult res;
  res.trajectory.r = r;
  res.trajectory.has_V = opt.lyapunov != nullptr;
  res.trajectory.switched = opt.switched;
  res.late_from = opt.late_fraction * opt.duration;
  res.late_max_abs_z.assign(static_cast<std::size_t>(r), 0.0);
  res.min_period_used = kInf;
  res.min_abs_u = kInf;
  res.best_max_abs_z = kInf;

  Signal phi(plant.phi), gamma(plant.gamma);
  const bool constant_forcing = is_constant(plant.phi) && is_constant(plant.gamma);

  double z[kMax];
  for (int i = 0; i < r; ++i) z[i] = z0[static_cast<std::size_t>(i)];
  const State zs(z, static_cast<std::size_t>(r));

  const double T = opt.duration;
  const double thr = opt.threshold;
  const double rec_dt = opt.max_rows > 0 ? T / static_cast<double>(opt.max_rows) : kInf;
  double next_rec = 0.0;

  auto make_sample = [&](double t, double u, int active) {
    Sample s;
    s.t = t;
    s.z.assign(z, z + r);
    s.u = u;
    s.V = opt.lyapunov ? opt.lyapunov->value(zs) : std::numeric_limits<double>::quiet_NaN();
    s.active = active;
    return s;
  };

  // Band tracking for the settling time: the last sampling instant outside the band and the
  // first one after it (both are added to the recording so settling_time() agrees).
  struct Snap {
    double t = 0, u = 0;
    double z[kMax] = {};
    int active = 0;
    bool set = false;
  };
  auto snap = [&](Snap& s, double tt, double uu, int act) {
    s.t = tt;
    s.u = uu;
    s.active = act;
    s.set = true;
    for (int i = 0; i < r; ++i) s.z[i] = z[i];
  };
  bool have_outside = false, inside_now = false;
  Snap last_out, entry;
  double entry_t = 0.0;
  bool was_inside = false;

  auto check_state = [&](double t) -> bool {
    for (int i = 0; i < r; ++i) {
      const double a = std::fabs(z[i]);
      if (!std::isfinite(z[i]) || a > opt.state_limit) {
        char buf[256];
        if (!std::isfinite(z[i]))
          std::snprintf(buf, sizeof buf, "diverged at t = %.6g s: z_%d is %s", t, i + 1, std::isnan(z[i]) ? "NaN" : "infinite");
        else
          std::snprintf(buf, sizeof buf, "diverged at t = %.6g s: |z_%d| = %.3g exceeds the state limit %.3g", t, i + 1, a,
                        opt.state_limit);
        res.status = RunStatus::diverged;
        res.message = buf;
        return false;
      }
    }
    return true;
  };

  double t = 0.0;
  long long step = 0;
  int prev_active = -1;
  double late_u_int = 0.0, late_time = 0.0;
  bool ok = check_state(0.0);
  double u = 0.0;
  int active = 0;
  while (ok) {
    active = law.active_branch(zs);
    u = law.control(zs);
    const double au = std::fabs(u);
    // Band and statistics at this sampling instant.
    double mz = 0.0;
    bool inside = true;
    for (int i = 0; i < r; ++i) {
      const double a = std::fabs(z[i]);
      mz = std::max(mz, a);
      inside = inside && a < thr;
    }
    res.best_max_abs_z = std::min(res.best_max_abs_z, mz);
    const bool at_end = !(t < T);
    if (!inside) {
      have_outside = true;
      if (opt.record) snap(last_out, t, u, active);
      entry.set = false;
    } else if (!was_inside) {
      entry_t = t;
      if (opt.record) snap(entry, t, u, active);
    }
    was_inside = inside;
    inside_now = inside;
    if (prev_active >= 0 && active != prev_active) res.switches.emplace_back(t, active);
    prev_active = active;
    if (t >= res.late_from)
      for (int i = 0; i < r; ++i)
        res.late_max_abs_z[static_cast<std::size_t>(i)] = std::max(res.late_max_abs_z[static_cast<std::size_t>(i)], std::fabs(z[i]));

    if (opt.record && (static_cast<std::size_t>(step) < opt.dense_steps || t >= next_rec || at_end)) {
      res.trajectory.samples.push_back(make_sample(t, u, active));
      next_rec = t + rec_dt;
    }
    if (at_end) break;
    if (opt.stop_after_settled > 0 && inside && t - entry_t >= opt.stop_after_settled) {
      res.status = RunStatus::settled_early;
      break;
    }

    res.max_abs_u = std::max(res.max_abs_u, au);
    if (au > 0) res.min_abs_u = std::min(res.min_abs_u, au);
    double h = opt.period.period(zs, active);
    if (t + h > T || T - (t + h) < 1e-3 * h) h = T - t;
    res.min_period_used = std::min(res.min_period_used, h);
    res.max_period_used = std::max(res.max_period_used, h);
    if (t + h > res.late_from) {
      const double part = t + h - std::max(t, res.late_from);
      late_u_int += au * part;
      late_time += part;
      res.late_max_abs_u = std::max(res.late_max_abs_u, au);
    }
    propagate(z, r, t, h, u, phi, gamma, constant_forcing);
    ++step;
    t = (T - (t + h) < 1e-12 * T) ? T : t + h;
    ok = check_state(t);
    if (opt.on_progress && (step & 0xFFFF) == 0) opt.on_progress(t);
  }

  res.steps = step;
  res.sim_time = t;
  res.final_z.assign(z, z + r);
  if (res.status == RunStatus::diverged) {
    res.converged = false;
    res.settling_time.reset();
    res.final_abs_u = std::numeric_limits<double>::quiet_NaN();
    if (opt.record) {
      Sample s;
      s.t = t;
      s.z.assign(z, z + r);
      s.u = std::numeric_limits<double>::quiet_NaN();
      s.V = std::numeric_limits<double>::quiet_NaN();
      res.trajectory.samples.push_back(s);
    }
  } else {
    res.final_abs_u = std::fabs(u);
    res.converged = inside_now;
    if (inside_now) res.settling_time = have_outside ? entry_t : 0.0;
  }
  if (late_time > 0) res.late_mean_abs_u = late_u_int / late_time;
  if (!std::isfinite(res.min_period_used)) res.min_period_used = 0;
  if (!std::isfinite(res.min_abs_u)) res.min_abs_u = 0;

  // Make the recording carry the exact last exit from and entry into the band.
  if (opt.record && res.converged) {
    auto& S = res.trajectory.samples;
    auto insert = [&](const Snap& sn) {
      if (!sn.set) return;
      auto it = std::lower_bound(S.begin(), S.end(), sn.t, [](const Sample& a, double tt) { return a.t < tt; });
      if (it != S.end() && it->t == sn.t) return;
      Sample s;
      s.t = sn.t;
      s.z.assign(sn.z, sn.z + r);
      s.u = sn.u;
      s.V = opt.lyapunov ? opt.lyapunov->value(State(sn.z, static_cast<std::size_t>(r)))
                         : std::numeric_limits<double>::quiet_NaN();
      s.active = sn.active;
      S.insert(it, s);
    };
    insert(last_out);
    insert(entry);
  }
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace hosm::app
