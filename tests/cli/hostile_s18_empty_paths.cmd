sh: "$RTLPLAN" run examples/whiteboard.yaml --duration 1 --log ''; echo "exit $?"; "$RTLPLAN" run examples/whiteboard.yaml --duration 1 --report ''
