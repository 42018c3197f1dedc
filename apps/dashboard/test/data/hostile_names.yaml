# The whiteboard scenario over hostile_names_spec.yaml, for the dashboard's end-to-end test.
name: hostile names
spec: hostile_names_spec.yaml
scene: hostile_scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  wipe_left: ../../../../examples/models/wipe_left.json
  wipe_right: ../../../../examples/models/wipe_right.json
  wipe_stain: {model: ../../../../examples/models/wipe_stain.json, at: stain}
press: 0.03
events:
  - {t: 0, choose: left}
