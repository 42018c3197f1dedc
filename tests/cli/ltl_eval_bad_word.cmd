ltl eval "G a" --word "a; cycle{a & !a}"
