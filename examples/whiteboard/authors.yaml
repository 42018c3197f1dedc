# The whiteboard task as the authors' shipped automaton has it (examples/specs/
# whiteboard_authors.ltl, 45 states): behaviours a-e, observations w-z, the scene's
# own observations under those names (whiteboard/scene.yaml). Where whiteboard.yaml
# reaches the stain before wiping it (at_stain), this formula lets the planner wipe
# at once ((y & z) -> F(c U d): d alone satisfies it), as the authors' automaton does.
task: whiteboard (the authors' automaton)
uncontrollable:
  w: the user chose the left half
  x: the user chose the right half
  y: the gripper holds the eraser
  z: the camera sees a stain on the board
controllable:
  a: {motion: wipe_left}
  b: {motion: wipe_right}
  c: {reach: stain, epsilon: 0.05, speed: 0.2}
  d: {motion: wipe_stain}
  e: {reach: eraser, epsilon: 0.05, speed: 0.2}
formula: |
  G((a & !b & !c & !d & !e) | (!a & b & !c & !d & !e) | (!a & !b & c & !d & !e) |
    (!a & !b & !c & d & !e) | (!a & !b & !c & !d & e)) &
  G(!y -> F e) & G((w & y & !z) -> X a) & G((x & y & !z) -> X b) &
  G((y & z) -> F c U d) & G(d -> X !c)
fallback: hold
