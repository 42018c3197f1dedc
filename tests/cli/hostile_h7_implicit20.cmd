sh: mkdir -p /tmp/rtlplan_cli_hostile && python3 tests/cli/data/hostile/make_inputs.py implicit20 /tmp/rtlplan_cli_hostile/i20.hoa && "$RTLPLAN" hoa /tmp/rtlplan_cli_hostile/i20.hoa
