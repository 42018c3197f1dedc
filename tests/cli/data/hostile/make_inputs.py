"""Inputs of the hostile CLI cases too large to keep in the repository.

    python3 make_inputs.py implicit20 OUT.hoa   # 2^20 implicitly labelled edges, 2 MB
    python3 make_inputs.py drawing100k OUT.txt  # 100,000 drawn trajectories
"""
import sys

kind, out = sys.argv[1], sys.argv[2]
with open(out, "w") as f:
    if kind == "implicit20":
        f.write("HOA: v1\nStates: 1\nStart: 0\nAP: 20 ")
        f.write(" ".join('"p%d"' % i for i in range(20)))
        f.write("\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n")
        f.write("0\n" * (1 << 20))
        f.write("--END--\n")
    elif kind == "drawing100k":
        f.write("".join("New trajectory\n%d 0\n%d 5\n%d 9\n" % (i, i, i + 3) for i in range(100000)))
    else:
        sys.exit("unknown input " + kind)
