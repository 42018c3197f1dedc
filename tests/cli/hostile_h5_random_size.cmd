ltl random --size 1000000000
