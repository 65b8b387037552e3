"""``python -m biped_course``: the command line (:mod:`biped_course.cli`)."""
import sys

from .cli import main

sys.exit(main())
