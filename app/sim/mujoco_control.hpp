#pragma once
// Driving a MuJoCo plant with a hosm::Law through mjcb_control.
//
// mjcb_control is one process-wide function pointer, called from mj_forward (so also once per
// mj_step, and four times per RK4 step at the stage times). One trampoline is installed; it
// forwards to the run that owns the mjData being stepped, found through a thread_local
// pointer that ControlledRun sets around its own mj_step calls. Runs in parallel threads
// therefore share no mutable state, and an mjData stepped by anyone else is left alone.
//
// The law is sampled with a zero-order hold keyed on d->time: it is evaluated at the start
// of the first physics step at or after each multiple of the control period, and its output
// is held; the callbacks from RK4 stages (d->time inside a step) only re-apply the held ctrl.
#include <mujoco/mujoco.h>

#include <cfloat>

#include <optional>
#include <string>
#include <vector>

#include "hosm/law.hpp"
#include "sim/mujoco_plant.hpp"
#include "sim/trajectory.hpp"

namespace hosm::app {

struct ControlConfig {
  const Law* law = nullptr;            // must outlive the run
  const Lyapunov* lyapunov = nullptr;  // optional: recorded as V; must be the law's own (Law::evaluate)
  bool switched = false;               // record the active branch
  double period = 1e-3;                // control period [s]
  int record_every = 1;                // record one sample (with V and the branch) every n updates
  double reference = 0;                // q_ref (rad or m)
  InputDisturbance disturbance{};
  StateLimits limits{};
};

/// The plant state the video needs at one frame time.
struct Snapshot {
  double t = 0;
  std::vector<double> qpos, qvel, act;
  double u = 0;
  std::vector<double> z;
  std::size_t sample = 0;  // number of trajectory samples recorded up to t
};

class ControlledRun {
 public:
  /// m and d stay owned by the caller; d must belong to m and not be stepped elsewhere.
  ControlledRun(const mjModel* m, mjData* d, const PlantLayout& layout, ControlConfig cfg);
  ControlledRun(const ControlledRun&) = delete;
  ControlledRun& operator=(const ControlledRun&) = delete;

  /// Evaluates the law at the current state (mj_forward) so the first step uses it.
  void start();
  /// Steps until d->time ≥ t_end − timestep/2 or divergence; false once diverged.
  bool step_until(double t_end);
  [[nodiscard]] bool diverged() const { return reason_.has_value(); }
  [[nodiscard]] const std::optional<std::string>& divergence() const { return reason_; }

  /// z = (s, ṡ[, s̈]) from the sensors, minus the reference.
  void read_z(const mjData* d, double* z) const noexcept;
  [[nodiscard]] double held_u() const noexcept { return u_; }
  /// The recording so far, with V and the active branch of every sample filled in.
  [[nodiscard]] const Trajectory& trajectory() noexcept {
    complete_trajectory();
    return traj_;
  }
  [[nodiscard]] Trajectory take_trajectory() {
    complete_trajectory();
    return std::move(traj_);
  }
  /// Fills V and the active branch of the samples recorded since the last call (after the
  /// physics loop: the callback records t, z and u only).
  void complete_trajectory() noexcept;
  [[nodiscard]] Snapshot snapshot() const;
  [[nodiscard]] long law_evaluations() const noexcept { return evaluations_; }
  /// Reserves room for a run of `duration` seconds (keeps allocation out of the loop).
  void reserve(double duration);

 private:
  friend void control_trampoline(const mjModel* m, mjData* d);
  void on_control(mjData* d) noexcept;
  void check_state(const mjData* d) noexcept;
  /// The message for a sample beyond the limits (or not finite): out of the hot path.
  [[gnu::cold, gnu::noinline]] void report_limits(const double* z) noexcept;
  void fail(std::string why) noexcept;

  const mjModel* m_;
  mjData* d_;
  PlantLayout lay_;
  ControlConfig cfg_;
  Trajectory traj_;
  double u_ = 0;
  long next_k_ = 0;             // index of the next control instant k·period
  double step_start_ = -1;      // d->time at the start of the current step
  long evaluations_ = 0;
  int until_record_ = 1;  // law evaluations left before the next recorded sample (no % per step)
  std::size_t completed_ = 0;  // samples whose V and branch are filled
  Signal gamma_, phi_;          // this run's own evaluators (signals may keep state)
  int warn_base_[mjNWARNING] = {};
  double limit_[kMaxOrder] = {};  // |z_i| limits, finite (DBL_MAX for none)
  double u_limit_ = DBL_MAX;      // |u| limit, finite
  std::optional<std::string> reason_;
};

/// The function installed as mjcb_control (once per process).
void control_trampoline(const mjModel* m, mjData* d);
/// Installs the trampoline; throws std::logic_error if another mjcb_control is installed.
void install_control_callback();

}  // namespace hosm::app
