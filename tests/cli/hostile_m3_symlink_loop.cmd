sh: mkdir -p /tmp/rtlplan_cli_hostile && ln -sfn /tmp/rtlplan_cli_hostile/loop.ltl /tmp/rtlplan_cli_hostile/loop.ltl && "$RTLPLAN" ltl print -F /tmp/rtlplan_cli_hostile/loop.ltl
