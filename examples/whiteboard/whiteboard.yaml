# Whiteboard wiping (paper §V-A, Table I, Fig. 4).
#
# How and why this differs from the formula printed in §V-A:
# - The printed conjuncts ((eraser & stain) -> sp) and (!eraser -> ep) lack G, so they
#   would bind only the first instant; the robot must react to every stain and every
#   drop, so both are under G here.
# - The printed G((eraser & stain) -> (sp U wstain)) lets the planner wipe at once
#   without reaching the stain (wstain satisfies the until immediately). Fig. 4 reaches
#   the stain first, then wipes it, so this spec observes at_stain (the pad is within
#   ε of the stain: near(x, stain), derived from the robot's state) and asks for sp
#   until then and wstain after.
# - left and right are the user's one choice; two independent observations would admit
#   left & right at once, where wleft and wright would both be owed (a deadlock the
#   static check reports). One observation, `left`, with right = !left, says it.
# The one-behaviour-at-a-time conjunct is added by rtlplan.
task: whiteboard
uncontrollable:
  eraser: the gripper holds the eraser
  left: the user chose the left half (else the right half)
  stain: the camera sees a stain on the board
  at_stain: the pad is on the stain
controllable:
  wleft: {motion: wipe_left}
  wright: {motion: wipe_right}
  wstain: {motion: wipe_stain}
  sp: {reach: stain, epsilon: 0.05, speed: 0.2}
  ep: {reach: eraser, epsilon: 0.05, speed: 0.2}
formula: |
  G(eraser & left & !stain -> wleft) &
  G(eraser & !left & !stain -> wright) &
  G(eraser & stain & !at_stain -> sp) &
  G(eraser & stain & at_stain -> wstain) &
  G(!eraser -> ep)
fallback: hold
