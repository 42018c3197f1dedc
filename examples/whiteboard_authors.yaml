# The whiteboard of Fig. 4 planned on the authors' 45-state automaton
# (whiteboard/authors.yaml): `rtlplan run examples/whiteboard_authors.yaml`, or
# `rtlplan serve` it to see that automaton laid out with the plan on it.
name: whiteboard (the authors' automaton)
spec: whiteboard/authors.yaml
scene: whiteboard/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  wipe_left: models/wipe_left.json
  wipe_right: models/wipe_right.json
  wipe_stain: {model: models/wipe_stain.json, at: stain}
press: 0.03
events:
  - {t: 0, choose: left}
  - {t: 15, choose: right}
  - {t: 25, stain: [0.45, 0.25], radius: 0.03}
  - {t: 40, push: [0, -35, 0], duration: 0.3}
  - {t: 52, choose: left}
