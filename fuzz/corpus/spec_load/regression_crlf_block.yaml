task: t
uncontrollable: {hot: the pan is hot}
controllable:
  stir: {motion: stir}
  press: {reach: [0.4, 0, 0.1], epsilon: 0.02, speed: 0.2}
formula: |
  G(hot -> stir) &
  G(!hot -> F press) &

assume: G(hot & !stir -> X hot)
