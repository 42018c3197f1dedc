# The whiteboard task under a random schedule (tests/builds/compare_builds.py runs it with
# several seeds on the dev and the release build). Seeds 9001-9003 of this schedule are the
# ones GCC 12's -O3 miscompile showed on (48 / 225 / 47 infeasible QPs).
name: whiteboard, random schedule
spec: ../../examples/whiteboard/whiteboard.yaml
scene: ../../examples/whiteboard/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  wipe_left: ../../examples/models/wipe_left.json
  wipe_right: ../../examples/models/wipe_right.json
  wipe_stain: {model: ../../examples/models/wipe_stain.json, at: stain}
press: 0.03
events:
  - {t: 0, choose: left}
random: {seed: 1, stain: 2, drop: 1, push: 2, choose: 2}
