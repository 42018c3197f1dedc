sh: "$RTLPLAN" ltl print -F - <&-
