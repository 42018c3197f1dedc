task: typo
uncontrollable:
  hot: the pan is hot
controllable:
  stir: {motion: stir}
  press: {reach: button, speed: 0}
formula: G(hot -> stir) & G(!hot -> F pres)
