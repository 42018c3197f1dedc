ltl simplify -F tests/cli/data/hostile/ltl_xor40.ltl
