# Handing cups over: give the cup to the guest when one is there (their hand moves:
# the reach follows it, deadline and all); fetch a cup whenever the gripper is empty;
# otherwise carry the cup with a slow sway.
task: handover
uncontrollable:
  cup: the gripper holds a cup
  human: a guest is there
controllable:
  give: {reach: hand, epsilon: 0.04, speed: 0.2}
  fetch: {reach: cup, epsilon: 0.03, speed: 0.2}
  carry: {motion: sway}
formula: |
  G(cup & human -> give) &
  G(!cup -> fetch) &
  G(cup & !human -> carry)
fallback: hold
