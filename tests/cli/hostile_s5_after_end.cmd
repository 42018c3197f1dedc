hoa tests/cli/data/hostile/hoa_after_end.hoa
