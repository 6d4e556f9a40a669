# Bad: two interpolated MOC pipes the scheme cannot run: one at Courant 2 (Δt = 2 ms, Δx/c = 1 ms),
# one with unsteady friction, whose history state needs the characteristics' feet at grid points.
simulation:
  duration: 1.0
  time_step: {dt: 2.0e-3}
defaults: {friction: none}
nodes:
  - {name: tank, type: reservoir, head: 100.0}
  - {name: joint, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.005}
pipes:
  - {name: coarse, from: tank, to: joint, length: 100.0, diameter: 0.1, wave_speed: 1000.0, dx: 1.0,
     moc: {interpolation: space_line}}
  - {name: history, from: joint, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0, friction: zielke,
     moc: {interpolation: space_line}}
