# Section 5, Figure 3: κ = −1/r = −1/3 (the case equivalent to Levant's controller): the
# control is bounded, |u| = (l_r + φ̄)/γ_m = (10 + 1)/2 = 5.5 whenever ω ≠ 0.
# kappa is written as the fraction -1/3 (parse_law evaluates it, so it is exactly the double
# −1.0/3, the value HongLaw compares against).
name: paper-hong-k-0.333
description: "Hong's law, kappa = -1/3, robust (Theorem 4), l = (1, 3, 10), from z0 = (1, 0, 0)"
paper: "Section 5, Figure 3 (kappa = -1/r): finite-time convergence using a bounded controller with a large discontinuous control at z = 0."
plant:
  type: chain
  r: 3
  z0: [1, 0, 0]
  phi: {type: sin, amplitude: 1, omega: 1}               # φ(t) = sin t
  gamma: {type: cos, amplitude: 1, omega: 1, offset: 3}  # γ(t) = 3 + cos t
  bounds: {gamma_m: 2, gamma_M: 4, phibar: 1}            # (H1) as in Section 5
law:
  type: hong
  kappa: -1/3
  gains: [1, 3, 10]
  robust: true
sim:
  duration: 20
  # |u| = 5.5 at every update, so z_3 chatters by about 40·h (measured): the 1e-4 band on
  # z_3 needs h ≤ 2.5e-6 near the origin. The adaptive rule reaches min_period = 2e-6.
  control_period: 1e-3
  adaptive: {min_period: 2e-6, max_period: 1e-2}
  threshold: 1e-4
  state_limit: 1e15
expect:
  converged: true
  abs_u: 5.5
