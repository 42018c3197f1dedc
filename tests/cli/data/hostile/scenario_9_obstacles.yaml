# A scene with 9 obstacles; the error belongs on the ninth.
name: whiteboard with nine obstacles
spec: ../../../../examples/whiteboard/whiteboard.yaml
scene: scene_9_obstacles.yaml
plant: kinematic
duration: 60
start: ready
motions:
  wipe_left: ../../../../examples/models/wipe_left.json
  wipe_right: ../../../../examples/models/wipe_right.json
  wipe_stain: {model: ../../../../examples/models/wipe_stain.json, at: stain}
