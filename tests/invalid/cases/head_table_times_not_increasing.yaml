# Bad: the head table of a reservoir goes back in time, and one of its points is not a pair.
simulation: {duration: 1.0, time_step: {courant: 1.0}}
defaults: {dx: 10.0}
nodes:
  - name: tank
    type: reservoir
    head: [[0.0, 50.0], [2.0, 52.0], [1.0, 51.0], [3.0]]
  - {name: cap, type: dead_end}
pipes:
  - {name: main, from: tank, to: cap, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
