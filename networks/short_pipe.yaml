# A very short pipe (a 1.5 m fitting) between two long ones. The fitting asks for dx = 0.25 m, six
# reaches of 0.25 ms travel time, so it limits Δt (`limiting_pipe` in summary.json). At that Δt the
# downstream pipe needs a −0.12 % wave-speed adjustment. All three pipes would be exact at
# Δt = 1/6000 s, 2/3 of it, but that is 50 % more steps, beyond the default search bracket
# (time_step.max_step_reduction: 0.1, docs/theory.md §4): Δt_max is kept. Check
# `wave_speed_adjustment` and `time_step_plan` in summary.json on short pipes.
name: short_pipe
description: long pipe, 1.5 m fitting, long pipe, valve closing in 50 ms
simulation:
  duration: 1.0                 # s
  time_step: {courant: 1.0}
defaults:
  friction: steady
  dx: 0.5                       # m
nodes:
  - {name: tank, type: reservoir, head: 40.0}            # m
  - {name: fitting_in, type: junction}
  - {name: fitting_out, type: junction}
  - name: valve
    type: end_valve
    initial_flow: 0.004                                  # m³/s
    maneuver: {type: linear, start: 0.1, end: 0.15}      # s
pipes:
  - {name: upstream, from: tank, to: fitting_in, length: 120.0, diameter: 0.10, wave_speed: 1200.0, roughness: 1.0e-5}
  - {name: fitting, from: fitting_in, to: fitting_out, length: 1.5, diameter: 0.08, wave_speed: 1000.0, roughness: 1.0e-5,
     dx: 0.25}
  - {name: downstream, from: fitting_out, to: valve, length: 80.0, diameter: 0.10, wave_speed: 1200.0, roughness: 1.0e-5}
outputs:
  sampling_interval: 1.0e-3     # s
  envelopes: [upstream, fitting, downstream]
