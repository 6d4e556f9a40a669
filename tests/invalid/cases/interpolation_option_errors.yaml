# Bad: space-line interpolation asked of an SPH pipe, and an unknown interpolation name.
simulation:
  duration: 1.0
  time_step: {courant: 1.0}
defaults: {friction: none, dx: 1.0}
nodes:
  - {name: tank, type: reservoir, head: 100.0}
  - {name: joint, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.005}
pipes:
  - {name: particles, from: tank, to: joint, length: 100.0, diameter: 0.1, wave_speed: 1000.0, solver: sph,
     moc: {interpolation: space_line}}
  - {name: misspelt, from: joint, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0,
     moc: {interpolation: spaceline}}
