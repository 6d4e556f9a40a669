# Bad: under a fixed dt of 1 ms the 1.5 m pipe (L/c = 1.5 ms) gets 1 reach (+50 %) or 2 (-25 %):
# no whole number of reaches keeps its wave speed within 5 %, and a second pipe (4.4 m at 1000 m/s:
# 4 reaches +10 %, 5 reaches -12 %) fails the same way.
simulation:
  duration: 1.0
  time_step: {dt: 1.0e-3}
defaults: {friction: none}
nodes:
  - {name: tank, type: reservoir, head: 100.0}
  - {name: joint, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.005}
pipes:
  - {name: first, from: tank, to: joint, length: 1.5, diameter: 0.1, wave_speed: 1000.0}
  - {name: second, from: joint, to: valve, length: 4.4, diameter: 0.1, wave_speed: 1000.0}
