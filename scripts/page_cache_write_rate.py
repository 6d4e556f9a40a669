#!/usr/bin/env python3
"""How fast this machine's page cache takes writes shaped like a sample block of results.h5
(docs/performance.md §Output): SERIES writes of ROWS doubles each, every series at its own place in
a new file (each dataset is contiguous, so one block's rows of the series lie far apart), BLOCKS
times; then the same bytes written sequentially. Prints each block's time and the rates.

    /usr/bin/python3 scripts/page_cache_write_rate.py [--series 25639] [--rows 728] [--blocks 5] [--dir /tmp]
"""
import argparse
import os
import sys
import tempfile
import time


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--series", type=int, default=25639, help="datasets written per block (the grid's sources)")
    parser.add_argument("--rows", type=int, default=728, help="rows of 8 bytes per series and block")
    parser.add_argument("--blocks", type=int, default=5)
    parser.add_argument("--dir", default=tempfile.gettempdir(), help="where the scratch file goes")
    args = parser.parse_args()
    values = b"\x01" * (args.rows * 8)
    planned = args.rows * args.blocks  # rows of each series in the file
    total = args.series * args.blocks * len(values)
    path = os.path.join(args.dir, f"surge_page_cache_{os.getpid()}.bin")
    try:
        descriptor = os.open(path, os.O_CREAT | os.O_TRUNC | os.O_WRONLY)
        start = time.perf_counter()
        for block in range(args.blocks):
            block_start = time.perf_counter()
            for series in range(args.series):
                os.pwrite(descriptor, values, (series * planned + block * args.rows) * 8 + 4096)
            print(f"block {block}: {time.perf_counter() - block_start:.3f} s")
        scattered = time.perf_counter() - start
        os.close(descriptor)
        os.unlink(path)
        descriptor = os.open(path, os.O_CREAT | os.O_TRUNC | os.O_WRONLY)
        start = time.perf_counter()
        for _ in range(args.blocks * args.series):
            os.write(descriptor, values)
        sequential = time.perf_counter() - start
        os.close(descriptor)
    finally:
        if os.path.exists(path):
            os.unlink(path)
    print(f"{args.series} series x {args.rows} rows x {args.blocks} blocks = {total / 1e6:.0f} MB: "
          f"at each series' place {total / scattered / 1e9:.2f} GB/s, sequential {total / sequential / 1e9:.2f} GB/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
