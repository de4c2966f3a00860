"""Command line: python -m ics SCENE [--N n] [--dims 2|3] [--hdx x] [--kernel k] -o ic.hdf5"""

import argparse
import sys

from benchmarks.scenes import SCENES, scene_module

from .gizmo_hdf5 import write_particles
from .kernels import DEFAULT_KERNEL, SUPPORT_OVER_H


def positive(kind):
    """argparse type: a number of `kind` (int or float) that must be > 0 and finite."""
    def check(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a {'whole ' if kind is int else ''}number") from None
        if not 0 < value < float("inf"):
            raise argparse.ArgumentTypeError(f"must be positive, got {text}")
        return value
    return check


def parse_args(argv):
    """Parse the command line."""
    parser = argparse.ArgumentParser(prog="python -m ics", description="Write a scene's initial conditions as a "
                                     "GIZMO HDF5 file (the layout of README.md; the header states the scene's units).")
    parser.add_argument("scene", choices=SCENES)
    parser.add_argument("--N", type=positive(int), default=None, help="particles per side (scene default)")
    parser.add_argument("--dims", type=int, choices=(2, 3), default=2)
    parser.add_argument("--hdx", type=positive(float), default=1.5, help="h/dx (Dehnen & Aly h)")
    parser.add_argument("--kernel", type=int, choices=sorted(SUPPORT_OVER_H),
                        default=DEFAULT_KERNEL, help="KERNEL_FUNCTION number")
    parser.add_argument("-o", "--output", required=True, help="IC file to write")
    return parser.parse_args(argv)


def main(argv=None):
    """Make the scene's particles and write them; print a one-line summary."""
    args = parse_args(sys.argv[1:] if argv is None else argv)
    scene = scene_module(args.scene)
    n = scene.DEFAULT_N if args.N is None else args.N
    try:
        particles = scene.make(n, args.dims, args.hdx, args.kernel)
        write_particles(args.output, particles)
    except (ValueError, OSError) as err:
        print(f"python -m ics {args.scene}: error: {err}", file=sys.stderr)
        return 1
    print(f"{args.output}: {args.scene}, {particles.n} particles, {args.dims}D, "
          f"box {particles.box_size}, H {particles.H[0]:.6g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
