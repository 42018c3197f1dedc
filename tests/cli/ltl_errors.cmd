ltl print "G (hot -> stir) & G (!hot -> F press" "a U U b"
