# The whiteboard task of the paper's Fig. 4, closed loop: `rtlplan run examples/whiteboard.yaml`.
# Wipe the half the user chose; when the camera sees a stain, reach it within its
# deadline and wipe it away; when a push knocks the eraser out of the gripper, reach
# it, pick it up, and go back to wiping.
name: whiteboard (Fig. 4)
spec: whiteboard/whiteboard.yaml
scene: whiteboard/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  wipe_left: models/wipe_left.json
  wipe_right: models/wipe_right.json
  wipe_stain: {model: models/wipe_stain.json, at: stain}   # learned on one stain, moved onto this one
press: 0.03
events:
  - {t: 0, choose: left}
  - {t: 15, choose: right}
  - {t: 25, stain: [0.45, 0.25], radius: 0.03}
  - {t: 40, push: [0, -35, 0], duration: 0.3}   # hard enough to knock the eraser out
  - {t: 52, choose: left}
