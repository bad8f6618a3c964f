#pragma once
// The perturbed integrator chain of the paper (System u.l.s.):
//   z_i' = z_{i+1} (i < r),   z_r' = φ(t) + γ(t) u,   r = 1..16,
// under sampled control: u is computed from z at the sampling instants t_k and held constant
// over [t_k, t_k + h_k) (zero-order hold).
//
// Integration between samples is exact for the chain part. With u held, the right-hand side
// of z_r depends on t only, f(t) = φ(t) + γ(t) u, so
//   z_i(t_k + τ) = Σ_{j=i}^{r} z_j(t_k) τ^{j−i}/(j−i)!  +  I_{r−i+1}(τ),
//   I_m(τ) = ∫_0^τ (τ − s)^{m−1}/(m−1)! f(t_k + s) ds.
// f is replaced on each piece by its quadratic interpolant at the 3 Gauss–Legendre nodes
// (exact for constant, affine and quadratic f; for sin/cos the error of z_r is O(τ^7) per
// step), and the pieces are cut at the jumps of square-wave and noise signals, so the only
// approximation is the smooth part of φ, γ. Constant φ, γ are integrated exactly.
//
// The sampling period (the "control period") is either fixed, or adaptive and keyed on the
// homogeneous size of the state (see PeriodRule): for a law of homogeneity degree κ with
// weights p_i = 1 + (i−1)κ, a closed-loop solution dilated by ε runs on a time scale
// multiplied by ε^{−κ}, so the hold period that keeps the same relative accuracy at every
// scale is h = h_0 · N(z)^{−κ},  N(z) = max_i |z_i|^{1/p_i}  (a homogeneous norm of degree 1).
// It is clamped to [min_period, max_period]: min_period fixes the accuracy reached near the
// origin (Levant: |z_i| ~ h^{r−i+1}), max_period keeps a floor on the resolution.
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hosm/law.hpp"
#include "sim/signals.hpp"
#include "sim/trajectory.hpp"

namespace hosm::app {

struct ChainPlant {
  int r = 3;
  SignalSpec phi = SignalSpec::sine(1.0, 1.0, 0.0);    // the paper: φ = sin t
  SignalSpec gamma = SignalSpec::cosine(1.0, 1.0, 3.0);  // the paper: γ = 3 + cos t
};

/// The hold period as a function of the state.
struct PeriodRule {
  double base = 1e-3;  // h_0: the fixed period, or the adaptive period at homogeneous size 1
  bool adaptive = false;
  double min_period = 1e-6;
  double max_period = 1e-2;
  int r = 3;
  double kappa[2] = {0.0, 0.0};  // homogeneity degree of the law by active branch (0 far, 1 near)
  double time_scale = 1.0;       // τ of a time-rescaled law: periods are divided by τ

  /// h(z) for the branch active at z.
  [[nodiscard]] double period(State z, int branch) const noexcept;
  /// N(z) = max_i |z_i|^{1/p_i} with p_i = 1 + (i−1)κ.
  [[nodiscard]] static double homogeneous_size(State z, double kappa) noexcept;
};

struct ChainSimOptions {
  double duration = 20.0;
  PeriodRule period;
  double threshold = 1e-4;      // the settling band |z_i| < threshold for every i
  double state_limit = 1e12;    // |z_i| above this (or a NaN/inf) stops the run as diverged
  double stop_after_settled = 0;  // > 0: stop once the run has been in the band this long
  double late_fraction = 0.9;   // "near the end" statistics are taken over t ≥ fraction·duration
  // Recording (the sweep turns it off).
  bool record = true;
  std::size_t max_rows = 100000;   // time-uniform decimation to about this many rows
  std::size_t dense_steps = 2000;  // the first steps are all recorded (fast transients)
  const Lyapunov* lyapunov = nullptr;  // recorded as V when given
  bool switched = false;               // record the active branch
  // Called every ~65k steps with the simulated time (progress display).
  std::function<void(double)> on_progress;
};

enum class RunStatus { completed, settled_early, diverged };
[[nodiscard]] const char* to_string(RunStatus s);

struct ChainRunResult {
  RunStatus status = RunStatus::completed;
  std::string message;                 // why a run diverged
  Trajectory trajectory;               // empty when options.record is false
  std::optional<double> settling_time; // from every sampling instant (the trajectory agrees)
  bool converged = false;              // in the band at the end of the run
  double sim_time = 0;                 // simulated time reached
  double wall_time = 0;                // seconds
  long long steps = 0;                 // control updates
  double min_period_used = 0, max_period_used = 0;
  double max_abs_u = 0;                // over every control update
  double min_abs_u = 0;                // smallest nonzero |u|
  double final_abs_u = 0;              // |u(z)| at the end of the run
  std::vector<double> final_z;
  double late_from = 0;                // start of the "near the end" window
  double late_max_abs_u = 0, late_mean_abs_u = 0;  // time-weighted mean of the held |u|
  std::vector<double> late_max_abs_z;  // per component, at the sampling instants
  double best_max_abs_z = 0;           // min over sampling instants of max_i |z_i|
  std::vector<std::pair<double, int>> switches;  // (time, new active branch), every instant
};

/// Runs the closed loop from z0 (z0.size() == plant.r == law.order()). Never throws for a
/// diverging run (status says so); throws std::invalid_argument for inconsistent arguments.
[[nodiscard]] ChainRunResult simulate_chain(const Law& law, const ChainPlant& plant, std::span<const double> z0,
                                            const ChainSimOptions& options);

/// One hold interval: advances z by h from t with the control u held, exactly for the chain
/// and cutting at the jumps of φ and γ (see the file comment).
void propagate_hold(std::span<double> z, double t, double h, double u, Signal& phi, Signal& gamma);

}  // namespace hosm::app
