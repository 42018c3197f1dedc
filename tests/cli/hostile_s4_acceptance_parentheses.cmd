hoa tests/cli/data/hostile/hoa_acc_unbalanced.hoa
