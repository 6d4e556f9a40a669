#!/usr/bin/python3
"""Speed-up of `surge run --threads N` on the generated 10 226-pipe grid (docs/performance.md §Threads).

    /usr/bin/python3 scripts/thread_speedup.py [--build build] [--threads 1,2] [--repeats 5] [--dx 10] [--duration 5]

Generates grid_72x72 (networks/large/README.md) into a temporary directory, runs it REPEATS times
for every thread count (interleaved, so a burst of load on a shared machine hits every count) under
/usr/bin/time -v, and prints per count the minimum of: the time-stepping loop (summary.json
`wall_seconds`), the process wall time and the process CPU time (user + system), the peak resident
memory, and the speed-ups against the first count. The minimum is the run least disturbed by other
load. It also checks that every results.h5 is bitwise identical to the first count's (every dataset,
compared as raw bits), and exits 1 if not.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from scaling_study import generate

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed_run(surge, network, out, threads):
    """One `surge run` under /usr/bin/time -v: (loop s, process wall s, process CPU s, peak RSS MiB)."""
    result = subprocess.run(["/usr/bin/time", "-v", surge, "run", network, "--out", out, "--threads", str(threads),
                             "--quiet"], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"surge run failed ({result.returncode}):\n{result.stderr}")
    fields = dict(re.findall(r"^\s*(.+?): (.+)$", result.stderr, re.M))
    clock = [float(part) for part in fields["Elapsed (wall clock) time (h:mm:ss or m:ss)"].split(":")]
    wall = sum(value * 60 ** (len(clock) - 1 - i) for i, value in enumerate(clock))
    cpu = float(fields["User time (seconds)"]) + float(fields["System time (seconds)"])
    with open(os.path.join(out, "summary.json")) as handle:
        summary = json.load(handle)
    return summary["wall_seconds"], wall, cpu, summary["peak_rss_bytes"] / 2**20


def datasets(path):
    """Every dataset by every name: walks the links, not the objects (visititems reports a dataset
    once, and a pipe end's head is a hard link to its node's head, docs/cli.md)."""
    values = {}

    def walk(group, prefix):
        for name in group.keys():
            item = group[name]
            if isinstance(item, h5py.Dataset):
                values[prefix + name] = item[()]
            else:
                walk(item, prefix + name + "/")

    with h5py.File(path) as handle:
        walk(handle, "")
    return values


def bitwise_equal(first, second):
    a, b = datasets(first), datasets(second)
    if a.keys() != b.keys():
        return False
    for name in a:
        x, y = np.asarray(a[name]), np.asarray(b[name])
        if x.shape != y.shape or x.tobytes() != y.tobytes():
            return False
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--rows", type=int, default=72)
    parser.add_argument("--columns", type=int, default=72)
    parser.add_argument("--dx", type=float, default=10.0, help="m")
    parser.add_argument("--duration", type=float, default=5.0, help="s")
    args = parser.parse_args()
    counts = [int(word) for word in args.threads.split(",")]
    surge = os.path.join(args.build, "surge")
    with tempfile.TemporaryDirectory(prefix="surge-speedup-") as directory:
        network = generate(directory, args.rows, args.columns, args.dx, args.duration)
        samples = {count: [] for count in counts}
        for repeat in range(args.repeats):
            for count in counts:
                samples[count].append(timed_run(surge, network, os.path.join(directory, f"t{count}"), count))
        identical = all(bitwise_equal(os.path.join(directory, f"t{counts[0]}", "results.h5"),
                                      os.path.join(directory, f"t{count}", "results.h5")) for count in counts[1:])
    machine = subprocess.run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2; nproc; cat /proc/loadavg"],
                             capture_output=True, text=True).stdout.split("\n")
    print(f"grid {args.rows}x{args.columns}, dx = {args.dx} m, {args.duration} s; machine {machine[0].strip()}, "
          f"{machine[1]} cores, load average before the table {machine[2].split()[0]}; minimum of {args.repeats} runs")
    print("| threads | loop wall (s) | process wall (s) | process CPU (s) | peak RSS (MiB) | loop speed-up | process wall speed-up |")
    print("|---|---|---|---|---|---|---|")
    base = [min(sample[i] for sample in samples[counts[0]]) for i in range(3)]
    for count in counts:
        best = [min(sample[i] for sample in samples[count]) for i in range(4)]
        print(f"| {count} | {best[0]:.3f} | {best[1]:.2f} | {best[2]:.2f} | {best[3]:.0f} | {base[0] / best[0]:.2f} | "
              f"{base[1] / best[1]:.2f} |")
    print("results.h5 bitwise identical across thread counts:", "yes" if identical else "NO")
    return 0 if identical else 1


if __name__ == "__main__":
    sys.exit(main())
