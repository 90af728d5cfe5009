"""``python -m rotorbody``: the ``rotorbody`` command (:mod:`rotorbody.cli`)."""

import sys

from rotorbody.cli import main

if __name__ == "__main__":
    sys.exit(main())
