import sys

from fprimepy.cli import main

sys.exit(main())
