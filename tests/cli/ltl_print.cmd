ltl print "G (a -> F b) & (c U d)" "a U (b U c)" --syntax spot
