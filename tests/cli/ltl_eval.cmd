ltl eval "G(h -> s) & G(!h -> F p)" "a U b" --word "h & s; cycle{p; h & s}"
