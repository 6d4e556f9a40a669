# Bad: max_step_reduction beyond 0.5 (the search would only add cost).
simulation:
  duration: 1.0
  time_step: {courant: 1.0, max_step_reduction: 0.8}
defaults: {friction: none, dx: 1.0}
nodes:
  - {name: r, type: reservoir, head: 10}
  - {name: e, type: dead_end}
pipes:
  - {name: p, from: r, to: e, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
