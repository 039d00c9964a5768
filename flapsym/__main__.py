"""python -m flapsym: the command line."""
import sys

from flapsym.codegen.cli import main

sys.exit(main())
