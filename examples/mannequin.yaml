# The mannequin task of the paper's Fig. 5, closed loop: `rtlplan run examples/mannequin.yaml`.
# Wipe the legs or the hands as the user chose, the back when the person gestures
# at it; dip the towel when it has dried (30 s after a dip); bring it to the bowl
# when the person comes to squeeze it.
name: mannequin (Fig. 5)
spec: mannequin/mannequin.yaml
scene: mannequin/scene.yaml
plant: kinematic
duration: 60
start: ready
motions:
  wipe_legs: models/legs.json
  wipe_hands: models/hands.json
  wipe_back: models/back.json
press: 0.03
events:
  - {t: 0, choose: legs}
  - {t: 10, set: back}
  - {t: 18, set: back, value: false}
  - {t: 22, choose: hands}
  - {t: 44, enter: person}
  - {t: 52, push: [0, 15, 0], duration: 0.3}
