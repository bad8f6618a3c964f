# The modified law at r = 5, kappa = -1/6 (= -1/(r+1)), c = 1, on the perturbed chain of Section 5
# (phi = sin t, gamma = 3 + cos t, gamma_m = 2, gamma_M = 4, phibar = 1), with the gains of
# `hosm tune --method weighted --law hm --r 5 --kappa=-1/6`. They are certified with the
# stage-weighted Lyapunov function V_a = sum a_i W_i^delta_i (stage_weights below; the law does
# not use them): with the paper's V (every a_i = 1) no gains below 1e12 were found. The
# certificate is the sampled level-set check (the interval check runs for r <= 3).
# `hosm certify` compares the measured settling time with the bound of Theorem 1.
name: certified-hm-r5
description: "the modified law at r = 5, kappa = -1/6, gains certified with a stage-weighted V"
plant:
  type: chain
  r: 5
  z0: [1, 0, 0, 0, 0]
  phi: {type: sin, amplitude: 1, omega: 1}               # φ(t) = sin t
  gamma: {type: cos, amplitude: 1, omega: 1, offset: 3}  # γ(t) = 3 + cos t
  bounds: {gamma_m: 2, gamma_M: 4, phibar: 1}            # (H1) as in Section 5
law:
  type: hm
  kappa: -1/6
  c: 1
  gains: [1, 1.0982851403078258, 4.770733181967603, 29.777408441090188, 892.2532456810168]
  stage_weights: [1, 3.166763096298711, 3.120967043528798, 0.002620149571814656, 1.4713526521916963e-12]
  robust: true
sim:
  duration: 20
  # Near the origin the sampled robust term chatters; its amplitude on z_5 falls with the hold
  # period (measured over 20..30 s: 8.8e-3 at 1e-4 s, 4.8e-6 at 1e-6 s): 1e-6 s keeps it inside
  # the 1e-4 band.
  control_period: 1e-6
  threshold: 1e-4
  state_limit: 1e15
expect:
  converged: true
