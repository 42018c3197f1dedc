# A motion bound to the model's plot (.svg) loaded the .json beside it.
name: whiteboard with a plot for a model
spec: ../../../../examples/whiteboard/whiteboard.yaml
scene: ../../../../examples/whiteboard/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  wipe_left: ../../../../examples/models/wipe_left.svg
  wipe_right: ../../../../examples/models/wipe_right.json
  wipe_stain: {model: ../../../../examples/models/wipe_stain.json, at: stain}
