# The kitchen task with no timeline: what happens comes from the Python loop of
# own_loop.py (its thermometer says when the pan is hot, its camera sends the spill).
name: kitchen_own_loop
spec: ../kitchen/kitchen.yaml
scene: ../kitchen/scene.yaml
plant: kinematic
duration: 40
start: ready
motions:
  stir: ../models/stir.json
  scoop: ../models/scoop.json
  wipe_spill: {model: ../models/wipe_spill.json, at: spill}
press: 0.03
