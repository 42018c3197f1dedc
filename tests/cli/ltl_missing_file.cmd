ltl print -F no/such/file.ltl
