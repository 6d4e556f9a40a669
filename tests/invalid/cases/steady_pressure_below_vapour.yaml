# Bad: the junction sits 50 m above a 10 m reservoir, so its steady pressure head is below vapour pressure.
simulation:
  duration: 1.0
  time_step: {courant: 1.0}
defaults: {friction: steady, dx: 10.0}
nodes:
  - {name: tank, type: reservoir, head: 10.0}
  - {name: hilltop, type: junction, elevation: 50.0, demand: 0.001}
  - {name: end, type: dead_end}
pipes:
  - {name: up, from: tank, to: hilltop, length: 100.0, diameter: 0.1, wave_speed: 1000.0, roughness: 1.0e-5}
  - {name: down, from: hilltop, to: end, length: 100.0, diameter: 0.1, wave_speed: 1000.0, roughness: 1.0e-5}
