translate "G(hot -> stir) & G(!hot -> F press)"
