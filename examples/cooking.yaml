# The cooking task (not from the paper), closed loop and in full pose:
# `rtlplan run examples/cooking.yaml` (add `--plant mujoco` for the dynamic plant).
# The spoon scoops from the pot, carries the food level to the pan and tips it in; the
# pan is hot from 12 s to 30 s and again from 44 s, and the spoon stirs it then, tilting
# as it goes round; a push on the spoon at 20 s.
name: cooking
spec: cooking/cooking.yaml
scene: cooking/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  pan_stir: models/pan_stir.json
events:
  - {t: 12, set: hot}
  - {t: 20, push: [0, 12, 0], duration: 0.3}
  - {t: 30, set: hot, value: false}
  - {t: 44, set: hot}
