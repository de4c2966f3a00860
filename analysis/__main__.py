"""Command line: python -m analysis ANALYSIS OUTDIR [options]  (prints JSON)"""

import importlib
import sys

from . import ANALYSES


def main(argv=None):
    """Dispatch to analysis.<ANALYSIS>.main with the remaining arguments."""
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] not in ANALYSES:
        print(f"usage: python -m analysis {{{','.join(ANALYSES)}}} OUTDIR [options]",
              file=sys.stderr)
        return 2
    return importlib.import_module(f"{__package__}.{argv[0]}").main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
