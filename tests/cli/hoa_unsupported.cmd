hoa tests/cli/data/unsupported.hoa
