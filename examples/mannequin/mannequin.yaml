# Wiping a mannequin (paper §V-B, Table II, Fig. 5).
#
# How and why this differs from the formula printed in §V-B:
# - The printed conjuncts conflict: with the towel wet and the person at the bowl, both
#   G(human & wet -> bp) and G(wet & leg & !back -> wleg) apply, and one behaviour at a
#   time cannot satisfy both (the static check finds the deadlock). Fig. 5 goes to the
#   bowl first, so here the person's presence takes priority over wiping, and the back
#   gesture over the legs and hands.
# - legs and hands are the user's one choice, as left/right on the whiteboard: one
#   observation, `leg`, with hands = !leg.
# - G(!human & wet -> true) says nothing and is dropped.
task: mannequin
uncontrollable:
  wet: the towel is wet
  leg: the user chose the legs (else the hands)
  back: the person gestures at the back
  human: the person is at the bowl to squeeze the towel
controllable:
  wleg: {motion: wipe_legs}
  whand: {motion: wipe_hands}
  wback: {motion: wipe_back}
  dp: {reach: dip, epsilon: 0.05, speed: 0.2}
  bp: {reach: bowl, epsilon: 0.05, speed: 0.2}
formula: |
  G(!wet -> dp) &
  G(wet & human -> bp) &
  G(wet & !human & back -> wback) &
  G(wet & !human & !back & leg -> wleg) &
  G(wet & !human & !back & !leg -> whand)
fallback: hold
