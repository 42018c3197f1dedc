# Demo recipes for the handover task (examples/handover.yaml). See
# docs/demo-recipes.md for every field.
#   rtlplan demos examples/handover/demos.yaml all -o examples/demos -n 3 --seed 1
motions:
  # Carrying the cup: a slow circle of radius 3 cm in front of the robot.
  sway:
    duration: 6.0
    strokes: {center: [0.45, 0.0, 0.35], stroke: [0.03, 0, 0], count: 1,
              travel: [0, 0.03, 0]}
