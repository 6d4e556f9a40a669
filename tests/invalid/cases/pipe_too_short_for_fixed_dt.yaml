# Bad: under a fixed dt of 1 ms the 0.3 m pipe (L/c = 0.3 ms) is too short for one reach within the
# 5 % wave-speed bound: one reach would run at c' = L/Δt = 300 m/s (-70 %).
simulation:
  duration: 1.0
  time_step: {dt: 1.0e-3}
defaults: {friction: none}
nodes:
  - {name: tank, type: reservoir, head: 100.0}
  - {name: upper, type: junction}
  - {name: lower, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.005}
pipes:
  - {name: first, from: tank, to: upper, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: short, from: upper, to: lower, length: 0.3, diameter: 0.1, wave_speed: 1000.0}
  - {name: last, from: lower, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
