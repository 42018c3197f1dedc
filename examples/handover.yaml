# The handover task (not from the paper), closed loop: `rtlplan run examples/handover.yaml`.
# A guest comes at 8 s and moves their hand while the robot reaches for it (the reach follows it); the cup is
# handed over, the next one fetched from the shelf; a push knocks the cup out at 30 s;
# a second guest comes at 40 s.
name: handover
spec: handover/handover.yaml
scene: handover/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  sway: models/sway.json
events:
  - {t: 8, enter: guest}
  - {t: 8.1, move: guest/hand, to: [0.66, 0.15, 0.35], duration: 2}
  - {t: 30, push: [0, -35, 0], duration: 0.3}
  - {t: 40, enter: guest}
  - {t: 40.1, move: guest/hand, to: [0.7, -0.15, 0.25], duration: 2}
