hoa tests/cli/data/spot_tgba.hoa
