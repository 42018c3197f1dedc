# Demo recipes for the kitchen task (examples/kitchen.yaml), on the bodies of
# examples/kitchen/scene.yaml. Every field: docs/demo-recipes.md.
#   rtlplan demos examples/kitchen/demos.yaml all -o examples/demos -n 3 --seed 1
motions:
  # Stirring: a circle of radius 5 cm in the pan, 4 cm above its bottom
  # (strokes with count 1 and the travel across the stroke make a circle).
  stir:
    duration: 4.0
    strokes: {center: [0.40, -0.28, 0.07], stroke: [0.05, 0, 0], count: 1,
              travel: [0, 0.05, 0]}
  # Scooping: an ellipse in the x–z plane over the pot, 10 cm wide and 8 cm high.
  scoop:
    duration: 5.0
    strokes: {center: [0.56, -0.05, 0.13], stroke: [0.05, 0, 0], count: 1,
              travel: [0, 0, 0.04]}
  # A spill of up to 6 cm: two strokes of ±4 cm over it in contact while moving 8 cm
  # across, back 6 cm up. The passes lie 4 cm apart: a phase-curve field on passes
  # closer than its pull can resolve may settle between two of them. The scenario
  # moves this motion onto wherever the spill is.
  wipe_spill:
    duration: 6.0
    strokes: {center: [0.45, 0.28, 0.02], stroke: [0.04, 0, 0], count: 2,
              travel: [0, 0.04, 0], lift: 0.06}
