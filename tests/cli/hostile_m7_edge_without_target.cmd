hoa tests/cli/data/hostile/hoa_no_target.hoa
