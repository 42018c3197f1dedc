hoa tests/cli/data/hostile/hoa_alias_twice.hoa
