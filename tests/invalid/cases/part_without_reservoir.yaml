# Bad: an inline valve with initial_flow fixes the flow into the part after it, but nothing fixes
# that part's heads (no reservoir there).
simulation: {duration: 1.0, time_step: {courant: 1.0}}
defaults: {dx: 10.0}
nodes:
  - {name: tank, type: reservoir, head: 50.0}
  - {name: valve, type: inline_valve, initial_flow: 0.002}
  - {name: town, type: junction, demand: 0.002}
  - {name: cap, type: dead_end}
pipes:
  - {name: feed, from: tank, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: main, from: valve, to: town, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: stub, from: town, to: cap, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
