# A spec with a deadlock, for `rtlplan check`: while the line is busy the robot must
# wait, yet it owes `go` infinitely often. If the line stays busy, no behaviour
# sequence satisfies the spec; the planner reports Deadlock and waits.
task: deadlock demo
uncontrollable:
  busy: the line is busy
controllable:
  go: {motion: go}
  wait: hold            # the built-in: stay where it was chosen
formula: G(busy -> wait) & G F go
fallback: wait
