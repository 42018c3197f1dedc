sh: "$RTLPLAN" ltl random --aps ''
