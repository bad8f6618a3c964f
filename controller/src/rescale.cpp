#include "hosm/rescale.hpp"

#include <cfloat>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hosm {

detail::StateRescaling::StateRescaling(double tau, int r) {
  if (!std::isfinite(tau) || !(tau > 0.0)) throw std::invalid_argument("tau: must be positive and finite");
  for (int i = 1; i <= r; ++i) factor_[static_cast<std::size_t>(i)] = std::pow(tau, 1 - i);
}

TimeRescaledLaw::TimeRescaledLaw(std::shared_ptr<const Law> base, double tau) : base_(std::move(base)), tau_(tau) {
  if (!base_) throw std::invalid_argument("rescale: no base law");
  scale_ = detail::StateRescaling(tau, base_->order());
  tau_r_ = std::pow(tau, base_->order());
}

void TimeRescaledLaw::rescale_state(State z, std::span<double> out) const noexcept { scale_.apply(z, out.data()); }

double TimeRescaledLaw::control(State z) const noexcept {
  std::array<double, kMaxOrder> y;  // (the first z.size() entries are written)
  rescale_state(z, std::span<double>(y.data(), z.size()));
  const double u = tau_r_ * base_->control(State(y.data(), z.size()));  // ω̄ = τ^r ω(z̄)
  return std::isfinite(u) ? u : std::copysign(DBL_MAX, u);
}

int TimeRescaledLaw::active_branch(State z) const noexcept {
  std::array<double, kMaxOrder> y{};
  rescale_state(z, std::span<double>(y.data(), z.size()));
  return base_->active_branch(State(y.data(), z.size()));
}

Evaluation TimeRescaledLaw::evaluate(State z) const noexcept {
  std::array<double, kMaxOrder> y{};
  rescale_state(z, std::span<double>(y.data(), z.size()));
  Evaluation e = base_->evaluate(State(y.data(), z.size()));
  const double u = tau_r_ * e.u;  // as control()
  e.u = std::isfinite(u) ? u : std::copysign(DBL_MAX, u);
  return e;
}

std::string TimeRescaledLaw::describe() const {
  std::ostringstream s;
  s << "rescaled(tau=" << tau_ << ") " << base_->describe();
  return s.str();
}

TimeRescaledLyapunov::TimeRescaledLyapunov(std::shared_ptr<const Lyapunov> base, double tau) : base_(std::move(base)) {
  if (!base_) throw std::invalid_argument("rescale: no base Lyapunov function");
  scale_ = detail::StateRescaling(tau, base_->order());
}

double TimeRescaledLyapunov::value(State z) const noexcept {
  std::array<double, kMaxOrder> y{};
  scale_.apply(z, y.data());
  return base_->value(State(y.data(), z.size()));
}

void TimeRescaledLyapunov::gradient(State z, std::span<double> grad) const noexcept {
  std::array<double, kMaxOrder> y{};
  scale_.apply(z, y.data());
  base_->gradient(State(y.data(), z.size()), grad);
  for (std::size_t i = 0; i < z.size(); ++i) grad[i] *= scale_.factor(i);  // chain rule through z̄_i
}

}  // namespace hosm
