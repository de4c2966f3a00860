"""Command-line options every benchmarks command spells the same way.

    --methods mfm,sph   (also accepted as --method; `run` takes exactly one method)
    --np k              MPI ranks per run, a whole number >= 1
    --verbose           print the metrics JSON that is always written to the run folder

Each helper adds the option to an argparse parser and checks the value when it is parsed,
so a bad value stops the command with argparse's usage line and a message naming the
option, before anything is built or run.
"""

import argparse

from .spec import METHOD_FLAGS


def methods_text(text):
    """argparse type of --methods: the comma-separated methods, checked; returns 'mfm,sph' form."""
    methods = [m.strip() for m in str(text).split(",") if m.strip()]
    if not methods:
        raise argparse.ArgumentTypeError(f"no method given; name one or more of {', '.join(sorted(METHOD_FLAGS))}, "
                                         "comma-separated")
    unknown = [m for m in methods if m not in METHOD_FLAGS]
    if unknown:
        raise argparse.ArgumentTypeError(f"unknown method {unknown[0]!r}; known: {', '.join(sorted(METHOD_FLAGS))}")
    return ",".join(methods)


def one_method(text):
    """argparse type of `run --method`: exactly one known method."""
    methods = methods_text(text).split(",")
    if len(methods) != 1:
        raise argparse.ArgumentTypeError(f"run takes one method, got {text!r} (compare runs several)")
    return methods[0]


def positive_int(text):
    """argparse type of a count that must be >= 1 (for example --np)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def positive_float(text):
    """argparse type of a length ratio or time that must be > 0 (for example --hdx)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value


def add_methods(parser, default="mfm,sph", dest="methods", single=False):
    """Add --methods (alias --method): comma-separated methods, or with single=True exactly one."""
    known = ", ".join(sorted(METHOD_FLAGS))
    if single:
        parser.add_argument("--method", "--methods", dest=dest, required=default is None, default=default,
                            type=one_method, help=f"the method ({known})")
    else:
        parser.add_argument("--methods", "--method", dest=dest, default=default, type=methods_text,
                            help=f"comma-separated methods ({known}; default {default})")


def add_nranks(parser, default=1):
    """Add --np (dest nranks): MPI ranks per run."""
    shown = "1" if default is None else str(default)
    parser.add_argument("--np", type=positive_int, default=default, dest="nranks",
                        help=f"MPI ranks per run (default {shown})")


def add_verbose(parser):
    """Add --verbose: print each run's metrics JSON (it is always in the run folder)."""
    parser.add_argument("--verbose", action="store_true",
                        help="print each run's metrics JSON too (always written to its metrics.json)")
