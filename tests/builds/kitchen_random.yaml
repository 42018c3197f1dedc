# The kitchen task under a random schedule (tests/builds/compare_builds.py).
name: kitchen, random schedule
spec: ../../examples/kitchen/kitchen.yaml
scene: ../../examples/kitchen/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  stir: ../../examples/models/stir.json
  scoop: ../../examples/models/scoop.json
  wipe_spill: {model: ../../examples/models/wipe_spill.json, at: spill}
press: 0.03
random: {seed: 1, stain: 2, push: 2, set: 2, enter: 2, move: 4, dry: 1}
