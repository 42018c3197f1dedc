# A kitchen task written only as files: press the oven's button whenever it rings;
# else wipe a spill the camera sees on the counter (reach it first, with a deadline);
# else stir the pan while it is hot; else scoop from the pot. The cook's hand is kept
# away from by the scene's barrier, whatever the spec asks.
task: kitchen
uncontrollable:
  ring: the oven's timer rings
  spill: the camera sees a spill on the counter
  at_spill: the pad is on the spill
  hot: the pan is hot
controllable:
  press: {reach: button, epsilon: 0.03, speed: 0.2}
  go_spill: {reach: spill, epsilon: 0.05, speed: 0.2}
  wipe: {motion: wipe_spill}
  stir: {motion: stir}
  scoop: {motion: scoop}
formula: |
  G(ring -> press) &
  G(!ring & spill & !at_spill -> go_spill) &
  G(!ring & spill & at_spill -> wipe) &
  G(!ring & !spill & hot -> stir) &
  G(!ring & !spill & !hot -> scoop)
fallback: hold
