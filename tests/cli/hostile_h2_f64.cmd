translate --stats -F tests/cli/data/hostile/ltl_F64.ltl
