import sys

from tamp_mj.cli import main

sys.exit(main())
