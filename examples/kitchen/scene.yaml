# A kitchen counter: a pan to stir while it is hot, a pot to scoop from, a counter
# where spills land, an oven timer that rings until its button is pressed, and a cook
# whose hand comes in and out and must be kept away from. Not from the paper: a task
# written only as files (docs/scene-format.md). See examples/kitchen.yaml.
scene: kitchen
workspace: {min: [0.15, -0.7, -0.8], max: [0.8, 0.7, 0.8]}
bodies:
  table:
    plane: {point: [0, 0, 0], normal: [0, 0, 1]}
    color: [0.55, 0.45, 0.35]       # drawn only: the counter's barrier below is a plane too
  counter:
    box: {center: [0.45, 0.28, 0.015], half: [0.15, 0.16, 0.005]}   # its top at z = 0.02 m
    color: [0.85, 0.85, 0.8]
    contact: true
    wipeable: {cell: 0.005, pad_radius: 0.03, remove_below: 0.05, latency: 0.3}
    # The pad presses, never 1 cm into it; as a barrier the box is the whole plane of
    # its top (z >= 0.01 m everywhere), which keeps the tool off the table as well.
    obstacle: {margin: -0.01}
  pan:
    cylinder: {center: [0.40, -0.28, 0.03], axis: [0, 0, 1], radius: 0.11, half_length: 0.03}
    color: [0.2, 0.2, 0.22]
  pot:
    cylinder: {center: [0.56, -0.05, 0.06], axis: [0, 0, 1], radius: 0.07, half_length: 0.06}
    color: [0.7, 0.7, 0.75]
  oven_button:
    box: {center: [0.36, -0.04, 0.02], half: [0.02, 0.02, 0.02]}
    color: [0.8, 0.1, 0.1]
timers:
  oven: {duration: 20, running: true, started_by: button}   # rings 20 s after each press
flags:
  hot: false            # the pan's thermometer
people:
  cook:
    present: false
    bodies:
      # A forearm reaching in from the far side of the table.
      hand:
        capsule: {center: [0.84, 0.05, 0.3], axis: [1, 0, 0], radius: 0.04, half_length: 0.07}
        color: [0.9, 0.65, 0.55]
        obstacle: {margin: 0.10}    # the tool keeps 10 cm from it
targets:
  button: [0.36, -0.04, 0.07]       # the pad on the oven's button
  spill: {stain: counter}           # the spill the camera sees on the counter
observations:
  ring: {expired: oven}
  hot: {flag: hot}
  spill: {dirty: counter}
  at_spill: {near: spill, within: 0.05}
random:
  stain: {on: counter, radius: [0.02, 0.03], inset: 0.02}
  push: {force: [5, 20], up: [0, 5], duration: [0.2, 0.5]}
  set: {flag: hot, hold: [5, 15]}
  enter: {person: cook, stay: [4, 10]}
  # The hand wanders over the far side of the table, at up to ~0.25 m/s.
  move:
    - {body: cook/hand, min: [0.76, -0.25, 0.2], max: [0.86, 0.35, 0.4], duration: [2, 4]}
  dry: oven             # the oven rings early
