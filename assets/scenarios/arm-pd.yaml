# The arm joint (models/arm_joint.xml, r = 2) lifted from hanging (θ = 0) to θ_ref = 1 rad
# under a PD baseline u = −k1 s − k2 ṡ (no robust term, no gravity
# compensation): it keeps a steady-state error where gravity and Coulomb friction balance k1 s. The true plant is drawn in the ranges;
# the input gain and a disturbance vary as in the paper: ctrl = (3 + cos t)·u + sin t [A].
# The law only knows the bounds (γ_m, γ_M, φ̄) derived from the ranges (see summary.json).
# Gains: the unit-chain gains, sped up by the time rescaling τ (settling time / τ).
name: arm-pd
description: arm joint under PD, unknown friction, inertia and gain
plant:
  type: mujoco
  model: models/arm_joint.xml
  reference: 1.0
  initial: {position: 0, velocity: 0}
  nominal: {frictionloss: 0.05, damping: 0.02, armature: 0.004, mass: 1.0, gain: 1.0}
  ranges:
    frictionloss: [0.02, 0.1]     # Coulomb friction of the gearbox [N·m]
    damping: [0.01, 0.04]         # viscous friction [N·m·s/rad]
    armature: [0.003, 0.006]      # rotor inertia through the gear [kg·m²]
    mass: [0.8, 1.2]              # link mass [kg] (its inertia scales with it)
    gain: [0.9, 1.1]              # torque constant multiplier
  seed: 11
  disturbance:                    # ctrl = gamma(t)·u + phi(t)
    phi: {type: sin, amplitude: 1, omega: 1}
    gamma: {type: cos, amplitude: 1, omega: 1, offset: 3}
  limits: {position: 4, velocity: 20}   # |θ̇| ≤ 20 rad/s is what φ̄ assumes
law:
  type: pd
  gains: [6, 0.5]
  robust: false
  label: PD
# The sign term of the robust law (φ̄/γ_m ≈ 3.7 A) chatters at the control period: 0.25 ms
# keeps |s| well below the threshold.
sim: {duration: 3, control_period: 2.5e-4, timestep: 2.5e-4, threshold: 1e-3}
video: {width: 640, height: 480, fps: 30}
