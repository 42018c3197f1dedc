# Handing cups to a guest: the robot holds a cup; a guest comes, holds out a hand that
# moves, takes the cup when the robot reaches it, and leaves; the next cup waits on a
# shelf. The guest's torso is kept away from. Not from the paper: a task written only
# as files (docs/scene-format.md). See examples/handover.yaml.
scene: handover
workspace: {min: [0.15, -0.7, -0.8], max: [0.8, 0.7, 0.8]}
bodies:
  tabletop:
    box: {center: [0.5, 0.0, -0.01], half: [0.35, 0.6, 0.01]}   # its top at z = 0
    color: [0.55, 0.45, 0.35]
    obstacle: {margin: 0.03}          # the tool keeps 3 cm above it, everywhere
  shelf:
    box: {center: [0.35, 0.38, 0.1], half: [0.08, 0.08, 0.1]}   # its top at z = 0.2 m
    color: [0.6, 0.6, 0.65]
holdables:
  cup:
    size: [0.03, 0.03, 0.045]
    color: [0.95, 0.95, 0.9]
    held: true
    drop_force: 25                    # a push harder than this knocks it out
    throw: 0.1
    lands_on: tabletop
    picked_by: cup                    # a completed reach to it grips it again
    pickup_delay: 0.3
    handed_to: guest                  # serving the guest hands it over...
    restock: [0.35, 0.38, 0.2]        # ...and the next one stands on the shelf
people:
  guest:
    present: false
    served_by: hand                   # the completed reach to their hand
    leaves_after: 1.5
    bodies:
      torso:
        capsule: {center: [0.98, 0.0, 0.3], axis: [0, 0, 1], radius: 0.15, half_length: 0.3}
        color: [0.4, 0.5, 0.7]
        obstacle: {margin: 0.05}      # the tool keeps 5 cm from them
      hand:
        sphere: {center: [0.68, 0.0, 0.3], radius: 0.04}
        color: [0.9, 0.65, 0.55]
targets:
  cup: {holdable: cup, offset: [0, 0, 0.045]}          # its top, where it is gripped
  hand: {person: guest, body: hand, offset: [-0.07, 0, 0]}   # in front of the hand
observations:
  cup: {holding: cup}
  human: {present: guest}
random:
  push: {force: [5, 20], up: [0, 5], duration: [0.2, 0.5]}
  drop: cup
  enter: guest                        # they stay until served
  # The hand moves while it is held out, at up to ~0.3 m/s.
  move:
    - {body: guest/hand, min: [0.62, -0.25, 0.2], max: [0.72, 0.25, 0.4], duration: [1, 3]}
