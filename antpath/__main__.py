"""``python -m antpath``: the same as the ``antpath`` command."""

import sys

from antpath._entry import main

sys.exit(main())
