# Inline valve: two reservoirs (150 m and 145 m) joined by two pipes with a valve in the middle whose
# loss coefficient K = 40 sets the steady flow (the steady solve finds Q0; no initial_flow is given).
# The valve closes in 0.2 s, less than 2L/c of either pipe, so the upstream side rises and the
# downstream side drops by about the Joukowsky head c·U0/g, each front reflecting at its reservoir.
# results.h5 holds /nodes/valve/head (upstream side), head_downstream and flow.
name: inline_valve
description: two reservoirs, a mid-line valve with a loss coefficient closing in 0.2 s
simulation:
  duration: 4.0                 # s
  time_step: {courant: 1.0}
defaults:
  friction: steady
  dx: 10.0                      # m
nodes:
  - {name: upper, type: reservoir, head: 150.0}        # m
  - {name: lower, type: reservoir, head: 145.0}        # m
  - name: valve
    type: inline_valve
    loss_coefficient: 40.0                             # -, ΔH = K Q|Q| / (2 g A²) at ξ = 1
    diameter: 0.20                                     # m, A of the valve bore
    maneuver: {type: linear, start: 0.5, end: 0.7}     # s; closes fully
pipes:
  - {name: upstream, from: upper, to: valve, length: 600.0, diameter: 0.20, wave_speed: 1200.0, roughness: 5.0e-5}
  - {name: downstream, from: valve, to: lower, length: 400.0, diameter: 0.20, wave_speed: 1200.0, roughness: 5.0e-5}
outputs:
  sampling_interval: 2.0e-3     # s
  envelopes: [upstream, downstream]
