name: fuzz seed
spec: whiteboard/whiteboard.yaml
scene: whiteboard/scene.yaml
duration: 20
motions:
  wipe_left: models/wipe_left.json
events:
  - {t: 0, choose: left}
  - {t: 5, stain: [0.45, 0.25], radius: 0.03}
  - {t: 8, push: [0, -35, 0], duration: 0.3}
random: {seed: 3, stain: 1000000000, push: 1}
