# Bad: an inline valve joins three pipes (it sits between exactly two).
simulation: {duration: 1.0, time_step: {courant: 1.0}}
defaults: {dx: 10.0}
nodes:
  - {name: tank, type: reservoir, head: 50.0}
  - {name: valve, type: inline_valve, loss_coefficient: 5.0}
  - {name: a_end, type: dead_end}
  - {name: b_end, type: dead_end}
pipes:
  - {name: feed, from: tank, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: a, from: valve, to: a_end, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: b, from: valve, to: b_end, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
