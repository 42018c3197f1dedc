# Check benchmark: 16 observations that matter, 59 automaton states. Each
# observation owes a behaviour while it holds; two conjuncts give the automaton structure.
task: sixteen observations
uncontrollable:
  o0: ''
  o1: ''
  o2: ''
  o3: ''
  o4: ''
  o5: ''
  o6: ''
  o7: ''
  o8: ''
  o9: ''
  o10: ''
  o11: ''
  o12: ''
  o13: ''
  o14: ''
  o15: ''
controllable:
  b0: {motion: m0}
  b1: {motion: m1}
  b2: {motion: m2}
  b3: {reach: [0.4, 0, 0.05], deadline: 3}
formula: |
  G(b0 -> X(b1 | b2)) & G(b3 -> X X b0) &
  G(o0 -> F b0) &
  G(o1 -> F b1) &
  G(o2 -> F b2) &
  G(o3 -> F b3) &
  G(o4 -> F b0) &
  G(o5 -> F b1) &
  G(o6 -> F b2) &
  G(o7 -> F b3) &
  G(o8 -> F b0) &
  G(o9 -> F b1) &
  G(o10 -> F b2) &
  G(o11 -> F b3) &
  G(o12 -> F b0) &
  G(o13 -> F b1) &
  G(o14 -> F b2) &
  G(o15 -> F b3)
