translate "G (a -> F b" "X"
