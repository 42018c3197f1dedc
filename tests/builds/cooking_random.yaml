# The cooking task (full pose) under a random schedule (tests/builds/compare_builds.py).
name: cooking, random schedule
spec: ../../examples/cooking/cooking.yaml
scene: ../../examples/cooking/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  pan_stir: ../../examples/models/pan_stir.json
random: {seed: 1, push: 3, set: 3}
