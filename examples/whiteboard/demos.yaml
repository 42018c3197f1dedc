# Demo recipes for the whiteboard task (examples/whiteboard.yaml): the motion
# patterns `rtlplan demos` makes synthetic human-like demonstrations of, one
# closed period each, on the board's top at z = 0.02 m (x 0.26–0.62 m). Each
# wipes in contact, then comes back lifted through the air. See
# docs/demo-recipes.md for every field.
#   rtlplan demos examples/whiteboard/demos.yaml -o examples/demos -n 3 --seed 1
motions:
  # The left half of the board (y < 0): three zig-zag strokes of ±13 cm along x
  # while travelling 36 cm across it, back 15 cm up.
  wipe_left:
    duration: 14.7
    strokes: {center: [0.44, -0.28, 0.02], stroke: [0.13, 0, 0], count: 3,
              travel: [0, -0.18, 0], lift: 0.15}
  # The right half (y > 0), the mirror image of wipe_left, demonstrated faster.
  wipe_right:
    duration: 11.6
    strokes: {center: [0.44, 0.28, 0.02], stroke: [0.13, 0, 0], count: 3,
              travel: [0, 0.18, 0], lift: 0.15}
  # A stain of about 6 cm: three short strokes of ±3 cm over it, back 6 cm up.
  # The scenario moves this motion onto wherever the stain is.
  wipe_stain:
    duration: 6.0
    strokes: {center: [0.45, 0.15, 0.02], stroke: [0.03, 0, 0], count: 3,
              travel: [0, 0.03, 0], lift: 0.06}
