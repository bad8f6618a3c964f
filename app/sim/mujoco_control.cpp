#include "sim/mujoco_control.hpp"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

namespace hosm::app {

namespace {

// The run whose mj_step is executing on this thread (null outside ControlledRun's calls).
thread_local ControlledRun* tl_current = nullptr;

// Sets tl_current for the duration of one call into MuJoCo and restores the previous value,
// so nested or interleaved runs on one thread (side-by-side rendering) stay separate.
class CurrentRun {
 public:
  explicit CurrentRun(ControlledRun* run) : prev_(tl_current) { tl_current = run; }
  ~CurrentRun() { tl_current = prev_; }
  CurrentRun(const CurrentRun&) = delete;
  CurrentRun& operator=(const CurrentRun&) = delete;

 private:
  ControlledRun* prev_;
};

const char* limit_name(int i) {
  static const char* names[] = {"limits.position", "limits.velocity", "limits.acceleration"};
  return names[i < 3 ? i : 2];
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

void control_trampoline(const mjModel* /*m*/, mjData* d) {
  ControlledRun* run = tl_current;
  if (run != nullptr && run->d_ == d) run->on_control(d);
}

void install_control_callback() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (mjcb_control != nullptr && mjcb_control != &control_trampoline)
      throw std::logic_error("another mjcb_control callback is installed");
    mjcb_control = &control_trampoline;
  });
  if (mjcb_control != &control_trampoline) throw std::logic_error("mjcb_control was replaced by someone else");
}

ControlledRun::ControlledRun(const mjModel* m, mjData* d, const PlantLayout& layout, ControlConfig cfg)
    : m_(m), d_(d), lay_(layout), cfg_(std::move(cfg)), gamma_(cfg_.disturbance.gamma), phi_(cfg_.disturbance.phi) {
  if (cfg_.law == nullptr) throw std::invalid_argument("ControlledRun: no law");
  if (cfg_.law->order() != lay_.order)
    throw std::invalid_argument("the law is for r = " + std::to_string(cfg_.law->order()) + " but the plant has r = " +
                                std::to_string(lay_.order));
  if (!(cfg_.period > 0)) throw std::invalid_argument("control period must be positive");
  if (cfg_.record_every < 1) throw std::invalid_argument("record_every must be >= 1");
  install_control_callback();
  install_mujoco_handlers();
  traj_.r = lay_.order;
  traj_.has_V = cfg_.lyapunov != nullptr;
  traj_.switched = cfg_.switched;
  // The hot path's limits: |z_i| ≤ limit and finite (an infinite limit still rejects inf and NaN).
  for (int i = 0; i < kMaxOrder; ++i) {
    const double lim = i < lay_.order ? cfg_.limits.of(i) : INFINITY;
    limit_[i] = std::isfinite(lim) ? lim : DBL_MAX;
  }
  u_limit_ = std::isfinite(cfg_.limits.control) ? cfg_.limits.control : DBL_MAX;
}

void ControlledRun::reserve(double duration) {
  const std::size_t n = static_cast<std::size_t>(duration / cfg_.period) / static_cast<std::size_t>(cfg_.record_every) + 2;
  // Touch the storage now (resize writes every sample, clear keeps the capacity), so that the
  // callback never takes a page fault on fresh memory while it records.
  const std::size_t had = traj_.samples.size();
  traj_.samples.resize(had + n);
  traj_.samples.resize(had);
}

void ControlledRun::read_z(const mjData* d, double* z) const noexcept {
  const mjtNum* sd = d->sensordata;
  z[0] = sd[lay_.sensor_pos] - cfg_.reference;
  z[1] = sd[lay_.sensor_vel];
  if (lay_.order == 3) {
    // The accelerometer's value from the last completed forward pass (acceleration sensors
    // run after this callback): the acceleration one physics step ago.
    const mjtNum* a = sd + lay_.sensor_acc;
    z[2] = a[0] * lay_.acc_axis[0] + a[1] * lay_.acc_axis[1] + a[2] * lay_.acc_axis[2];
  }
}

void ControlledRun::fail(std::string why) noexcept {
  if (!reason_) reason_ = std::move(why) + " at t = " + num(d_->time) + " s";
}

void ControlledRun::on_control(mjData* d) noexcept {
  // RK4 stages and any forward at another time keep the ctrl set at the start of the step.
  if (d->time != step_start_) return;
  const double period = cfg_.period;
  if (d->time >= static_cast<double>(next_k_) * period - 1e-9 * period) {
    double z[kMaxOrder];
    read_z(d, z);
    const int r = lay_.order;
    while (static_cast<double>(next_k_) * period <= d->time + 1e-9 * period) ++next_k_;
    ++evaluations_;
    u_ = cfg_.law->control(State(z, static_cast<std::size_t>(r)));
    if (--until_record_ == 0) {
      // A recorded sample keeps t, z and u; V and the active branch are functions of z alone
      // (the laws are memoryless), so complete_trajectory() fills them after the run, outside
      // the physics loop. (reserve() keeps push_back from allocating.)
      until_record_ = cfg_.record_every;
      Sample& s = traj_.samples.emplace_back();
      s.t = d->time;
      s.z.assign(z, z + r);
      s.u = u_;
      s.V = NAN;
    }
    // One test for every limit (NaN fails every comparison); the message is built out of line.
    bool ok = std::fabs(u_) <= u_limit_;
    for (int i = 0; i < r; ++i) ok &= std::fabs(z[i]) <= limit_[i];
    if (!ok) [[unlikely]]
      report_limits(z);
  }
  const double t = d->time;
  d->ctrl[lay_.actuator] = gamma_(t) * u_ + phi_(t);
}

void ControlledRun::report_limits(const double* z) noexcept {
  for (int i = 0; i < lay_.order; ++i) {
    if (!std::isfinite(z[i])) {
      fail("non-finite state z" + std::to_string(i + 1));
      break;
    }
    if (std::fabs(z[i]) > cfg_.limits.of(i)) {
      fail("|z" + std::to_string(i + 1) + "| = " + num(std::fabs(z[i])) + " beyond " + limit_name(i) + " = " +
           num(cfg_.limits.of(i)));
      break;
    }
  }
  if (!std::isfinite(u_) || std::fabs(u_) > cfg_.limits.control)
    fail("|u| = " + num(std::fabs(u_)) + " beyond limits.control = " + num(cfg_.limits.control));
}

void ControlledRun::check_state(const mjData* d) noexcept {
  // MuJoCo resets the data on a bad qacc (time goes back to 0): a run that ignored the
  // warning would loop for ever, so any new warning of that kind ends the run.
  static const std::pair<int, const char*> fatal[] = {{mjWARN_BADQACC, "MuJoCo warning: bad qacc (unstable simulation)"},
                                                      {mjWARN_BADQPOS, "MuJoCo warning: bad qpos"},
                                                      {mjWARN_BADQVEL, "MuJoCo warning: bad qvel"},
                                                      {mjWARN_BADCTRL, "MuJoCo warning: bad ctrl"},
                                                      {mjWARN_INERTIA, "MuJoCo warning: singular inertia"}};
  for (const auto& [w, what] : fatal)
    if (d->warning[w].number > warn_base_[w]) {
      fail(what);
      return;
    }
  const double q = d->qpos[lay_.qpos_adr], v = d->qvel[lay_.dof];
  if (!std::isfinite(q) || !std::isfinite(v)) fail("non-finite joint state");
  for (int i = 0; i < m_->na; ++i)
    if (!std::isfinite(d->act[i])) fail("non-finite actuator state");
}

void ControlledRun::start() {
  for (int i = 0; i < mjNWARNING; ++i) warn_base_[i] = d_->warning[i].number;
  next_k_ = static_cast<long>(std::ceil(d_->time / cfg_.period - 1e-9));
  CurrentRun guard(this);
  step_start_ = d_->time;
  mj_forward(m_, d_);
  check_state(d_);
}

bool ControlledRun::step_until(double t_end) {
  CurrentRun guard(this);
  const double half = 0.5 * m_->opt.timestep;
  while (!reason_ && d_->time < t_end - half) {
    step_start_ = d_->time;
    mj_step(m_, d_);
    check_state(d_);
  }
  return !reason_;
}

void ControlledRun::complete_trajectory() noexcept {
  // u, V and the branch from one pass of the law per sample (Law::evaluate: the same u as the
  // callback's control()); V from the Lyapunov function only for laws that compute none.
  for (std::size_t k = completed_; k < traj_.samples.size(); ++k) {
    Sample& s = traj_.samples[k];
    const State zs(s.z.data(), s.z.size());
    const Evaluation e = cfg_.law->evaluate(zs);
    s.V = cfg_.lyapunov == nullptr ? NAN : (std::isnan(e.V) ? cfg_.lyapunov->value(zs) : e.V);
    s.active = cfg_.switched ? e.branch : 0;
  }
  completed_ = traj_.samples.size();
}

Snapshot ControlledRun::snapshot() const {
  Snapshot s;
  s.t = d_->time;
  s.qpos.assign(d_->qpos, d_->qpos + m_->nq);
  s.qvel.assign(d_->qvel, d_->qvel + m_->nv);
  s.act.assign(d_->act, d_->act + m_->na);
  s.u = u_;
  s.z.resize(static_cast<std::size_t>(lay_.order));
  read_z(d_, s.z.data());
  s.sample = traj_.samples.size();
  return s;
}

}  // namespace hosm::app
