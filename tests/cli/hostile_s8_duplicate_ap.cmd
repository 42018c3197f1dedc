hoa tests/cli/data/hostile/hoa_dup_ap.hoa
