import sys

from bestpick.cli import main

sys.exit(main())
