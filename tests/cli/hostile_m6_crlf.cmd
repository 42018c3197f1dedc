translate -F tests/cli/data/hostile/ltl_crlf_col.ltl
