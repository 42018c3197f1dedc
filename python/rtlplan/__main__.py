"""``python3 -m rtlplan sweep|falsify ...``: what ``rtlplan sweep`` and ``rtlplan falsify`` run."""
import sys

from .sweeps import main

sys.exit(main())
