# The handover task under a random schedule (tests/builds/compare_builds.py).
name: handover, random schedule
spec: ../../examples/handover/handover.yaml
scene: ../../examples/handover/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  sway: ../../examples/models/sway.json
random: {seed: 1, enter: 3, move: 4, drop: 1, push: 2}
