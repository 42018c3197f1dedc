translate --stats="%s states, %e edges, %t transitions, %a sets, deterministic %d: %f" "G(a -> F b)" "a U b"
