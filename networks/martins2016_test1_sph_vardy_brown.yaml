# The seed paper's comparison on its reference rig, test 1 (Pamplona et al., §5; experiment of
# Martins et al. 2016): the pipe solved by corrected SPH with Vardy–Brown's unsteady friction, the
# pairing the seed studies; networks/martins2016_test1.yaml is the same rig with MOC and steady
# friction. Reservoir → one copper pipe → valve discharging to atmosphere, closed by the seed's
# 8th-power law.
# Numbers are the seed's as printed; shared/physics.md §6 notes their discrepancies:
#  * kinematic viscosity 1.040e-6 m²/s is as stated, but the seed's Re0 = 4540 implies ≈ 1.004e-6
#    (probably a typo); we keep the stated value.
#  * roughness 1 mm (ε/d = 0.05) is implausible for copper; steady friction is tiny on this rig
#    (≈ 0.1 m over the pipe), so it barely matters. Kept as stated.
#  * Q0 is given and the valve head H0 follows from the steady state (seed eq. 20 writes H_R').
name: martins2016_test1_sph_vardy_brown
description: Seed rig test 1 with SPH and Vardy-Brown unsteady friction, Q0 = 0.717e-4 m³/s, H_R = 46.14 m, 8th-power closure on [0.269, 0.303] s
fluid:
  density: 1000.0              # kg/m³ (seed §5)
  kinematic_viscosity: 1.040e-6 # m²/s (seed §5, as stated)
  gravity: 9.806               # m/s² (seed §5)
simulation:
  duration: 1.0                # s (seed §5: 1.000 s simulated)
  time_step: {courant: 1.0}    # Δt of the MOC file, for a like-for-like comparison (the seed's SPH used 0.994)
defaults:
  solver: sph                  # symplectic Euler, α = 0.8 (docs/sph.md)
  friction: vardy_brown        # convolution with Vardy–Brown's weighting, fitted to this pipe's Re0 (docs/friction.md)
  dx: 0.02                     # m (seed §5: Δx = 0.020 m, 762 particles)
nodes:
  - name: reservoir
    type: reservoir
    head: 46.14                   # m, H_R (seed §5)
  - name: valve
    type: end_valve
    initial_flow: 0.717e-4           # m³/s, Q0 (seed §5)
    maneuver:                  # seed eq. (21): ξ = 1 − ((t − t_i)/(t_c − t_i))^8
      type: power
      start: 0.269             # s, t_i (seed §5)
      end: 0.303               # s, t_c (seed §5: closure lasts 0.034 s)
      exponent: 8
pipes:
  - name: pipe
    from: reservoir
    to: valve
    length: 15.22              # m (seed §5: 15.220 m)
    diameter: 0.020            # m (seed §5)
    wave_speed: 1250.0         # m/s (seed §5)
    roughness: 1.0e-3          # m (seed §5: 1 mm, see note above)
outputs:
  sampling_interval: 1.0e-4    # s
  probes:
    - {name: midpoint, pipe: pipe, x: 7.61}
  envelopes: [pipe]
