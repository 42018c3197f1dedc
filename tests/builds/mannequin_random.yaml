# The mannequin task under a random schedule (tests/builds/compare_builds.py).
name: mannequin, random schedule
spec: ../../examples/mannequin/mannequin.yaml
scene: ../../examples/mannequin/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  wipe_legs: ../../examples/models/legs.json
  wipe_hands: ../../examples/models/hands.json
  wipe_back: ../../examples/models/back.json
press: 0.03
events:
  - {t: 0, choose: legs}
random: {seed: 1, set: 1, enter: 1, dry: 1, push: 2, choose: 3}
