ltl simplify "G(h -> s) & G(!h -> F p)" --syntax spin
