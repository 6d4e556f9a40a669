#!/usr/bin/env python3
"""Process CPU time (user + system) of a command over repeated runs: the minimum (the run least
disturbed by the rest of the machine) and the median (what a user sees on a busy one), with wall
times. docs/performance.md quotes it for `surge run`, `surge --help` and the bare MOC loop.

    /usr/bin/python3 scripts/process-time.py [--runs 15] [--label TEXT] COMMAND [ARGS...]
"""
import argparse
import statistics
import sys

from process_timing import process_times


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=15)
    parser.add_argument("--label", default=None, help="what to call the command in the output line")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    if not args.command:
        parser.error("a command to time is required")
    cpu, wall = process_times(args.command, args.runs)
    label = args.label or " ".join(args.command)
    print(f"{label}: process CPU time over {args.runs} runs: min {min(cpu) * 1e3:.1f} ms, median "
          f"{statistics.median(cpu) * 1e3:.1f} ms; wall min {min(wall) * 1e3:.1f} ms, median "
          f"{statistics.median(wall) * 1e3:.1f} ms")


if __name__ == "__main__":
    sys.exit(main())
