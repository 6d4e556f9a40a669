# Pressure-dependent demand and a time-varying reservoir: a tank whose level rises 4 m between
# t = 0.5 s and 1.5 s (a head table) feeds a district whose leakage/outlets are an emitter
# Q = k √(H − z) on top of a constant demand, and a hydrant (end valve) whose flow follows from its
# loss coefficient in the steady state. The rising tank head travels to the district and raises its
# outflow; then the hydrant closes, and the emitter absorbs part of the resulting surge.
name: emitter_demand
description: reservoir head table, emitter junction and an end valve sized by its loss coefficient
simulation:
  duration: 8.0                 # s
  time_step: {courant: 1.0}
defaults:
  friction: steady
  dx: 10.0                      # m
nodes:
  - name: tank
    type: reservoir
    head: [[0.0, 50.0], [0.5, 50.0], [1.5, 54.0], [10.0, 54.0]]   # (t s, H m): held at the ends
  - name: district
    type: junction
    elevation: 5.0                                    # m, emitter discharges at z
    demand: 0.004                                     # m³/s at any pressure
    emitter_coefficient: 0.002                        # m^2.5/s, k in Q = k √(H − z)
  - name: hydrant
    type: end_valve
    elevation: 2.0                                    # m
    loss_coefficient: 3.0                             # -, ΔH = K Q² / (2 g A²) at ξ = 1
    diameter: 0.04                                    # m, A of the outlet
    maneuver: {type: linear, start: 3.0, end: 5.0}    # s
pipes:
  - {name: main, from: tank, to: district, length: 1000.0, diameter: 0.25, wave_speed: 1100.0, roughness: 5.0e-5}
  - {name: branch, from: district, to: hydrant, length: 300.0, diameter: 0.15, wave_speed: 1000.0, roughness: 5.0e-5}
outputs:
  sampling_interval: 5.0e-3     # s
  envelopes: [main, branch]
