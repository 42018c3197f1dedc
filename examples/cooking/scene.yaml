# A stove top: a pot to scoop food from and a pan to drop it into and stir while it is
# hot. The spoon's orientation matters: it turns to scoop, is carried level, and tips
# over the pan to drop the food. Not from the paper: a full-pose task written only as
# files (docs/scene-format.md). See examples/cooking.yaml.
scene: cooking
workspace: {min: [0.15, -0.7, 0.02], max: [0.8, 0.7, 0.8]}
bodies:
  table:
    plane: {point: [0, 0, 0], normal: [0, 0, 1]}
    color: [0.55, 0.45, 0.35]
    obstacle: {margin: 0.02}        # the spoon keeps 2 cm off the stove top
  pan:
    cylinder: {center: [0.40, -0.28, 0.03], axis: [0, 0, 1], radius: 0.11, half_length: 0.03}
    color: [0.2, 0.2, 0.22]
  pot:
    cylinder: {center: [0.56, 0.05, 0.06], axis: [0, 0, 1], radius: 0.07, half_length: 0.06}
    color: [0.7, 0.7, 0.75]
flags:
  hot: false                                              # the pan's thermometer
  loaded: {value: false, set_by: in_pot, cleared_by: into_pan}   # food in the spoon
  over: {value: false, set_by: over_pan, cleared_by: into_pan}    # carried to the pan
targets:
  in_pot: [0.56, 0.05, 0.10]        # the spoon in the pot, turned to scoop
  over_pan: [0.40, -0.28, 0.16]     # above the pan, carried level
  into_pan: [0.40, -0.28, 0.11]     # low over the pan, tipped to drop the food
observations:
  hot: {flag: hot}
  loaded: {flag: loaded}
  at_pan: {flag: over}
random:
  push: {force: [5, 15], up: [0, 5], duration: [0.2, 0.5]}
  set: {flag: hot, hold: [5, 15]}
