translate --stats -F tests/cli/data/hostile/ltl_GF16.ltl
