# Demo recipes for the cooking task (examples/cooking.yaml), on the bodies of
# examples/cooking/scene.yaml: demos that turn the tool (a full-pose motion).
#   rtlplan demos examples/cooking/demos.yaml all -o examples/demos -n 3 --seed 1
#   rtlplan learn examples/demos/pan_stir_*.csv --method fourier --pose full -o examples/models/pan_stir
motions:
  # Stirring the pan: a circle of radius 5 cm, 4 cm above its bottom, while the spoon,
  # pointing down, tilts by up to 0.35 rad forwards and back and 0.2 rad sideways, a
  # quarter of a turn apart (the tilt goes round with the spoon).
  pan_stir:
    duration: 4.0
    strokes: {center: [0.40, -0.28, 0.08], stroke: [0.05, 0, 0], count: 1,
              travel: [0, 0.05, 0]}
    turn: {amplitude: [0.35, 0.2, 0], phase: [0, 1.5708, 0]}
