# The whiteboard scene with names like markup, for the dashboard's
# end-to-end test: the page must show them as text, never parse them.
# Otherwise examples/whiteboard/scene.yaml.
scene: whiteboard
workspace: {min: [0.15, -0.7, -0.8], max: [0.8, 0.7, 0.8]}
bodies:
  board:
    box: {center: [0.45, 0.0, 0.015], half: [0.2, 0.5, 0.005]}   # its top at z = 0.02 m
    color: [0.95, 0.95, 0.95]
    contact: true
    # Stains go only when swept in contact: a 5 mm coverage map, gone below 5 % left;
    # the camera reports them (and their removal) 0.3 s late.
    wipeable: {cell: 0.005, pad_radius: 0.03, remove_below: 0.05, latency: 0.3}
    # Never deeper than 1 cm into the board: the barrier also bounds the pressing force.
    obstacle: {margin: -0.01}
holdables:
  eraser:
    size: [0.03, 0.015, 0.01]
    color: [0.2, 0.2, 0.7]
    held: true
    drop_force: 25        # a push harder than this knocks it out (N)
    throw: 0.12           # it lands 12 cm along the push
    lands_on: board
    picked_by: eraser     # the completed reach to the target below grips it again...
    pickup_delay: 0.3     # ...after the gripper closed (s)
choices:
  '<img id=injected_choice src=x>': {options: [left, '<img id=injected_option src=x>'], initial: left}
flags:
  '<img id=injected_flag src=x>': false
targets:
  stain: {stain: board}        # the stain the camera sees, on the board's surface
  eraser: {holdable: eraser}   # where the eraser lies
observations:
  eraser: {holding: eraser}
  left: {choice: '<img id=injected_choice src=x>', is: left}
  stain: {dirty: board}
  at_stain: {near: stain, within: 0.05}   # near(x, stain), the reach's epsilon
random:
  stain: {on: board, radius: [0.02, 0.03], inset: 0.02}   # what the wiping motion covers
  push: {force: [5, 20], up: [0, 5], duration: [0.2, 0.5]}  # below the eraser's drop force
  choose: '<img id=injected_choice src=x>'
  drop: eraser
