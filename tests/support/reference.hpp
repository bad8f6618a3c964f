#pragma once
// Straightforward reference evaluations, written as the paper prints them (std::pow per term,
// exponents recomputed on every call). Used by the tests as an independent oracle and by the
// benchmark as the baseline the library must beat.
#include <cmath>
#include <span>
#include <vector>

namespace hosm::reference {

inline double sig(double a, double alpha) {
  if (a == 0.0) return 0.0;
  return std::pow(std::fabs(a), alpha) * (a > 0 ? 1.0 : -1.0);
}

/// ω^H_κ of Theorem 2, term by term.
inline double hong(std::span<const double> z, double kappa, std::span<const double> l) {
  const int r = static_cast<int>(z.size());
  auto p = [&](int i) { return 1.0 + (i - 1) * kappa; };
  const double beta0 = p(2);
  double v = 0.0;
  for (int i = 1; i <= r; ++i) {
    const double beta = i == 1 ? beta0 : (beta0 + 1.0) / p(i) - 1.0;
    const double e = i == 1 ? 1.0 : (p(i) + kappa) / (p(i) * beta);
    v = -l[static_cast<std::size_t>(i - 1)] * sig(sig(z[static_cast<std::size_t>(i - 1)], beta) - sig(v, beta), e);
  }
  return v;
}

/// V^H = Σ W_i with the closed form printed after Theorem 2.
inline double hong_V(std::span<const double> z, double kappa, std::span<const double> l) {
  const int r = static_cast<int>(z.size());
  auto p = [&](int i) { return 1.0 + (i - 1) * kappa; };
  const double beta0 = p(2);
  double v = 0.0, V = 0.0;
  for (int i = 1; i <= r; ++i) {
    const double beta = i == 1 ? beta0 : (beta0 + 1.0) / p(i) - 1.0;
    const double e = i == 1 ? 1.0 : (p(i) + kappa) / (p(i) * beta);
    const double zi = z[static_cast<std::size_t>(i - 1)];
    V += (std::pow(std::fabs(zi), beta + 1) - std::pow(std::fabs(v), beta + 1)) / (beta + 1) - sig(v, beta) * (zi - v);
    v = -l[static_cast<std::size_t>(i - 1)] * sig(sig(zi, beta) - sig(v, beta), e);
  }
  return V;
}

/// ω^HM_κ of Theorem 3 and V̄ = Σ W_i^{(c+1)/(c+p_i)}.
inline double hm(std::span<const double> z, double kappa, std::span<const double> l, double c, double* V = nullptr) {
  const int r = static_cast<int>(z.size());
  double v = 0.0, sumV = 0.0;
  for (int i = 1; i <= r; ++i) {
    const double pi = 1.0 + (i - 1) * kappa, m = c / pi;
    const double zi = z[static_cast<std::size_t>(i - 1)];
    const double W = (std::pow(std::fabs(zi), m + 1) - std::pow(std::fabs(v), m + 1)) / (m + 1) - sig(v, m) * (zi - v);
    sumV += std::pow(std::max(0.0, W), (c + 1) / (c + pi));
    v = -l[static_cast<std::size_t>(i - 1)] * sig(sig(zi, m) - sig(v, m), (pi + kappa) / c);
  }
  if (V) *V = sumV;
  return v;
}

}  // namespace hosm::reference
