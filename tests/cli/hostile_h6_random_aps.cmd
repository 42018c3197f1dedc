ltl random --num-aps 1000000000
