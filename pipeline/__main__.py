"""``python -m pipeline +study=NAME [key=value ...]`` (see pipeline.app)."""

import sys

from pipeline.app import main

if __name__ == "__main__":
    sys.exit(main())
