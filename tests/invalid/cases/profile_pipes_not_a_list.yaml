# Bad: outputs.profiles.pipes is a word other than 'all' (a list of pipe names, or 'all', expected).
simulation:
  duration: 1.0
  time_step: {courant: 1.0}
defaults:
  dx: 1.0
nodes:
  - {name: tank, type: reservoir, head: 50.0}
  - {name: valve, type: end_valve, initial_flow: 0.001}
pipes:
  - {name: main, from: tank, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
outputs:
  profiles:
    pipes: every
