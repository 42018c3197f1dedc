# The kitchen task (not from the paper), closed loop: `rtlplan run examples/kitchen.yaml`.
# The oven rings at 20 s and is pressed; a spill at 12 s is reached and wiped; the pan
# is hot from 5 s to 25 s and again from 40 s; the cook's hand comes in at 30 s,
# wanders, and leaves at 45 s.
name: kitchen
spec: kitchen/kitchen.yaml
scene: kitchen/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  stir: models/stir.json
  scoop: models/scoop.json
  wipe_spill: {model: models/wipe_spill.json, at: spill}   # moved onto the spill
press: 0.03
events:
  - {t: 5, set: hot}
  - {t: 12, stain: [0.40, 0.30], radius: 0.025}
  - {t: 25, set: hot, value: false}
  - {t: 30, enter: cook}
  - {t: 32, move: cook/hand, to: [0.78, -0.1, 0.25], duration: 3}
  - {t: 40, set: hot}
  - {t: 45, leave: cook}
