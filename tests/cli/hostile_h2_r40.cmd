translate --stats -F tests/cli/data/hostile/ltl_R40.ltl
