# Bad: an inline valve with initial_flow from the lower reservoir towards the higher one: its head
# loss would have to be negative.
simulation: {duration: 1.0, time_step: {courant: 1.0}}
defaults: {dx: 10.0, friction: none}
nodes:
  - {name: low, type: reservoir, head: 40.0}
  - {name: high, type: reservoir, head: 50.0}
  - {name: valve, type: inline_valve, initial_flow: 0.002}
pipes:
  - {name: a, from: low, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: b, from: valve, to: high, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
