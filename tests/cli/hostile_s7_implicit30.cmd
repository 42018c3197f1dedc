hoa tests/cli/data/hostile/hoa_implicit_ap30.hoa
