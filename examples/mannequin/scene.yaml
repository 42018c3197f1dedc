# The mannequin of the paper's Fig. 5 (§V-B): legs, hands and back to wipe, a towel
# that dries 30 s after it was dipped into a bowl, and a person who comes to the bowl
# to squeeze it. See docs/scene-format.md for every field.
scene: mannequin
workspace: {min: [0.15, -0.7, -0.8], max: [0.8, 0.7, 0.8]}
bodies:
  table:
    plane: {point: [0, 0, 0], normal: [0, 0, 1]}
    color: [0.6, 0.5, 0.4]
    obstacle: {margin: 0.03}        # the tool keeps 3 cm above the table
  legs:
    cylinder: {center: [0.42, -0.3, 0.15], axis: [0, 1, 0], radius: 0.07, half_length: 0.25}
    color: [0.9, 0.8, 0.7]
    contact: true
    obstacle: {margin: -0.01}       # the pad presses, but never 1 cm into them
  hands:
    cylinder: {center: [0.4, 0.38, 0.3], axis: [1, 0, 0], radius: 0.035, half_length: 0.15}
    color: [0.9, 0.8, 0.7]
    contact: true
    obstacle: {margin: -0.01}
  back:
    # z = 0.25 - 1.5 (y - 0.12)^2 over x 0.30..0.60, y 0.04..0.22 (centred at y 0.13)
    patch: {center: [0.45, 0.12, 0.25], half: [0.15, 0.09], curvature: [0, -1.5]}
    color: [0.9, 0.8, 0.7]
    contact: true
    # MuJoCo's stand-in: a thin slab whose top is 3 mm below the ridge, the mean height
    # where the strokes run, so that reaches passing by are not blocked by a body the
    # kinematic plant does not have.
    mujoco: {box: {center: [0.45, 0.13, 0.237], half: [0.15, 0.09, 0.01]}}
  bowl:
    cylinder: {center: [0.66, -0.08, 0.03], axis: [0, 0, 1], radius: 0.06, half_length: 0.03}
    color: [0.3, 0.5, 0.8]
timers:
  towel: {duration: 30, running: true, started_by: dip}   # wet for 30 s after a dip
flags:
  back: false          # the person gestures at the back
choices:
  part: {options: [legs, hands], initial: legs}
people:
  person:
    present: false
    served_by: bowl    # the completed reach over the bowl brings them the towel...
    leaves_after: 2    # ...they squeeze it and leave 2 s later
    bodies:
      body: {sphere: {center: [0.8, -0.1, 0.3], radius: 0.12}, color: [0.9, 0.6, 0.5]}
targets:
  dip: [0.66, -0.08, 0.1]      # into the bowl
  bowl: [0.66, -0.08, 0.25]    # over it, for the person
observations:
  wet: {timer: towel}
  leg: {choice: part, is: legs}
  back: {flag: back}
  human: {present: person}
random:
  push: {force: [5, 20], up: [0, 5], duration: [0.2, 0.5]}
  choose: part
  set: {flag: back, hold: [5, 15]}
  enter: person
  dry: towel
