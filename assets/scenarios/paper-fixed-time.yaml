# Section 4.2 / Section 5, Figures 5-6: the fixed-time law: Hong's ω^H_{+1/4} while
# V_{−1/4}(z) > B = 1, then ω̄_{−1/4} (the modified law, c = 1). The paper reports that the
# convergence time never exceeds 8.5 s, for any initial condition (`hosm sweep` checks it).
name: paper-fixed-time
description: "fixed-time switched law (Section 4.2): kappa +1/4 far, -1/4 near, robust, l = (1, 3, 10), from z0 = (1, 0, 0)"
paper: "Section 5, Figures 5-6: fixed-time convergence; the convergence time will not exceed 8.5 s for any initial condition (|z_i| < 1e-4)."
plant:
  type: chain
  r: 3
  z0: [1, 0, 0]
  phi: {type: sin, amplitude: 1, omega: 1}               # φ(t) = sin t
  gamma: {type: cos, amplitude: 1, omega: 1, offset: 3}  # γ(t) = 3 + cos t
  bounds: {gamma_m: 2, gamma_M: 4, phibar: 1}            # (H1) as in Section 5
law:
  type: fixed-time
  kappa_far: 1/4     # k1 > 0, away from the origin
  kappa: -1/4        # k2 < 0, near the origin
  inner: hm
  gains: [1, 3, 10]
  robust: true
sim:
  duration: 20
  # h = control_period · N(z)^(−κ) with the κ of the active branch: far from the origin
  # (κ = +1/4) the period shrinks like |z|^(−1/4), the law's own time scale, so the sweep
  # stays accurate up to |z0| = 1e8; near the origin (κ = −1/4) it shrinks down to min_period.
  control_period: 1e-3
  adaptive: {min_period: 2e-5, max_period: 1e-3}
  threshold: 1e-4
  state_limit: 1e15
expect:
  converged: true
  settling_time_max: 8.5
