# Cooking with the spoon's orientation (full pose): scoop from the pot with the spoon
# turned, carry the food level to the pan, tip it in, and stir the pan while it is hot.
# Each reach also reaches an orientation within its angle_tolerance by its deadline; the
# stir is a full-pose motion learned from turning demos (examples/cooking/demos.yaml).
task: cooking
uncontrollable:
  hot: the pan is hot
  loaded: the spoon holds food
  at_pan: the spoon is over the pan
controllable:
  # Tool-down is [0, 1, 0, 0]; the spoon turns about the tool's y axis.
  scoop: {reach: in_pot, orientation: [0, 0.9689, 0, 0.2474], angle_tolerance: 0.1,
          deadline: 3.0}
  carry: {reach: over_pan, orientation: [0, 1, 0, 0], angle_tolerance: 0.1, deadline: 3.5}
  drop: {reach: into_pan, orientation: [0, 0.8776, 0, -0.4794], angle_tolerance: 0.1,
         deadline: 2.5}
  stir: {motion: pan_stir}
formula: |
  G(loaded & !at_pan -> carry) &
  G(loaded & at_pan -> drop) &
  G(!loaded & hot -> stir) &
  G(!loaded & !hot -> scoop)
fallback: hold
