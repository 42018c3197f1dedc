sh: "$RTLPLAN" translate --stats -F tests/cli/data/hostile/ltl_X999.ltl | sed -E 's/[0-9.]+ ms/T ms/' | cut -c1-48
