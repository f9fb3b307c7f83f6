"""`python -m fdem ...` is the `fdem` command."""
import sys

from .cli import main

sys.exit(main())
