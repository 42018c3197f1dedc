model import examples/models/wipe_left.npy --demo /dev/zero -o /tmp/rtlplan_cli_hostile/m
