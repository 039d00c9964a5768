"""python -m flapsym: the command line."""
import sys

from flapsym.cli.main import main

sys.exit(main())
