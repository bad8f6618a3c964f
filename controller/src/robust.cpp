#include "hosm/robust.hpp"

#include <cfloat>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hosm/sig.hpp"

namespace hosm {

void PlantBounds::validate() const {
  auto bad = [](const char* name, double v, const char* need) {
    std::ostringstream s;
    s << name << ": " << need << ", got " << v;
    throw std::invalid_argument(s.str());
  };
  if (!std::isfinite(gamma_m) || !(gamma_m > 0.0)) bad("gamma_m", gamma_m, "must be positive and finite");
  if (!std::isfinite(gamma_M) || gamma_M < gamma_m) bad("gamma_M", gamma_M, "must be finite and >= gamma_m");
  if (!std::isfinite(phibar) || phibar < 0.0) bad("phibar", phibar, "must be non-negative and finite");
}

RobustLaw::RobustLaw(std::shared_ptr<const Law> nominal, PlantBounds bounds, double P, double Q)
    : nominal_(std::move(nominal)), bounds_(bounds), P_(P), Q_(Q) {
  if (!nominal_) throw std::invalid_argument("robust: no nominal law");
  bounds_.validate();
  if (!std::isfinite(P) || P < 1.0) throw std::invalid_argument("P: Theorem 4 needs P >= 1");
  if (!std::isfinite(Q) || Q < 1.0) throw std::invalid_argument("Q: Theorem 4 needs Q >= 1");
  gain_ = P_ / bounds_.gamma_m;  // (no division per call)
  offset_ = P_ * Q_ * bounds_.phibar / bounds_.gamma_m;
}

double RobustLaw::from_nominal(double omega) const noexcept {
  // u = P (ω + Q φ̄ sign ω) / γ_m (eq. transf, Theorem 4).
  const double mag = gain_ * std::fabs(omega) + offset_;
  return sign0(omega) * (std::isfinite(mag) ? mag : DBL_MAX);
}

double RobustLaw::control(State z) const noexcept { return from_nominal(nominal_->control(z)); }

std::string RobustLaw::describe() const {
  std::ostringstream s;
  s << "robust(P=" << P_ << ",Q=" << Q_ << ",gamma_m=" << bounds_.gamma_m << ",phibar=" << bounds_.phibar << ") "
    << nominal_->describe();
  return s.str();
}

}  // namespace hosm
