"""``python -m rotorbody``: the ``rotorbody`` command (:mod:`rotorbody.cli`)."""

import sys

from rotorbody.cli import main

sys.exit(main())
