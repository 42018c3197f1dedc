# The paper's Fig. 3 example (§IV-A): stir while the pan is hot; once it cools,
# press the button eventually.
task: hot pan
uncontrollable:
  hot: the pan is hot
controllable:
  stir: {motion: stir}
  press: {reach: button, epsilon: 0.02, speed: 0.2}
formula: G(hot -> stir) & G(!hot -> F press)
fallback: hold
