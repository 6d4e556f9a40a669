# Bad: one valve gives both initial_flow and loss_coefficient, another neither, a third a diameter
# without a loss coefficient.
simulation: {duration: 1.0, time_step: {courant: 1.0}}
defaults: {dx: 10.0}
nodes:
  - {name: tank, type: reservoir, head: 50.0}
  - {name: tee, type: junction}
  - {name: both, type: end_valve, initial_flow: 0.001, loss_coefficient: 2.0}
  - {name: neither, type: end_valve}
  - {name: bore, type: end_valve, initial_flow: 0.001, diameter: 0.05}
pipes:
  - {name: feed, from: tank, to: tee, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: a, from: tee, to: both, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: b, from: tee, to: neither, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: c, from: tee, to: bore, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
