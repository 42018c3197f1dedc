ltl print "G(a -> F[0,5] b) & G[2] c"
