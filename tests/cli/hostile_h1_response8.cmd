translate --stats -F tests/cli/data/hostile/ltl_response8.ltl
