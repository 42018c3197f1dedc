ltl random --num-aps 2 --size 8 -n 5 --seed 3
