# Demo recipes for the mannequin task (examples/mannequin.yaml): the motion
# patterns `rtlplan demos` makes synthetic human-like demonstrations of, one
# closed period each, on the bodies of examples/mannequin/scene.yaml. See
# docs/demo-recipes.md for every field.
#   rtlplan demos examples/mannequin/demos.yaml -o examples/demos -n 3 --seed 1
motions:
  # The legs: a cylinder of radius 7 cm along y (axis at x 0.42, z 0.15). The pad
  # swings ±0.6 rad round it three times while moving 40 cm along it, then comes
  # back 6 cm off its surface.
  legs:
    duration: 7.3
    wrap: {center: [0.42, -0.3, 0.15], travel: [0, 0.2, 0], side: [1, 0, 0],
           radius: 0.07, sweep: 0.6, count: 3, lift: 0.06}
  # The hands: a cylinder of radius 3.5 cm along x (axis at y 0.38, z 0.3); four
  # swings of ±0.9 rad round it over 24 cm, back 6 cm off it.
  hands:
    duration: 13.4
    wrap: {center: [0.4, 0.38, 0.3], travel: [0.12, 0, 0], side: [0, 1, 0],
           radius: 0.035, sweep: 0.9, count: 4, lift: 0.06}
  # The back: the curved patch z = 0.25 − 1.5 (y − 0.12)²; two strokes of ±6 cm
  # across it (along y, the height following the curve) while moving 30 cm up
  # it along x, back down 8 cm above it.
  back:
    duration: 5.4
    strokes: {center: [0.45, 0.12, 0.25], stroke: [0, 0.06, 0], count: 2,
              travel: [0.15, 0, 0], lift: 0.08, curvature: [0, -1.5]}
