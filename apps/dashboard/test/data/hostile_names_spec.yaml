# The whiteboard spec with a behaviour named like markup: the page must
# show the name as text, never parse it (it reaches the automaton's edge labels).
task: whiteboard
uncontrollable:
  eraser: the gripper holds the eraser
  left: the user chose the left half (else the right half)
  stain: the camera sees a stain on the board
  at_stain: the pad is on the stain
controllable:
  '<img id=injected src=x>': {motion: wipe_left}
  wright: {motion: wipe_right}
  wstain: {motion: wipe_stain}
  sp: {reach: stain, epsilon: 0.05, speed: 0.2}
  ep: {reach: eraser, epsilon: 0.05, speed: 0.2}
formula: |
  G(eraser & left & !stain -> "<img id=injected src=x>") &
  G(eraser & !left & !stain -> wright) &
  G(eraser & stain & !at_stain -> sp) &
  G(eraser & stain & at_stain -> wstain) &
  G(!eraser -> ep)
fallback: hold
