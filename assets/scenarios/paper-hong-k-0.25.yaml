# Section 5, Figure 2: Hong's law with −1/r < κ = −1/4 < 0, robust (Theorem 4): finite-time
# convergence; the control is unbounded away from the origin and its discontinuity tends to
# the minimum φ̄/γ_m = 0.5 at the origin.
name: paper-hong-k-0.25
description: "Hong's law, kappa = -1/4, robust (Theorem 4), l = (1, 3, 10), from z0 = (1, 0, 0)"
paper: "Section 5, Figure 2 (-1/3 < kappa < 0): finite-time convergence by an unbounded controller with a minimum amplitude of the discontinuous control at z = 0."
plant:
  type: chain
  r: 3
  z0: [1, 0, 0]
  phi: {type: sin, amplitude: 1, omega: 1}               # φ(t) = sin t
  gamma: {type: cos, amplitude: 1, omega: 1, offset: 3}  # γ(t) = 3 + cos t
  bounds: {gamma_m: 2, gamma_M: 4, phibar: 1}            # (H1) as in Section 5
law:
  type: hong
  kappa: -1/4
  gains: [1, 3, 10]
  robust: true
sim:
  duration: 20
  # Adaptive hold period (κ < 0: it shrinks as the state gets small), clamped below at
  # min_period = 2e-5, where the sampled-control accuracy is |z_3| ≈ 3·h ≈ 6e-5 < threshold.
  control_period: 1e-3
  adaptive: {min_period: 2e-5, max_period: 1e-2}
  threshold: 1e-4
  state_limit: 1e15
expect:
  converged: true
  late_abs_u: 0.5
  late_abs_u_rtol: 0.1
