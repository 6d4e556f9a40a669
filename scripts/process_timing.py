"""Process CPU time (user + system) and wall time of a command over repeated runs, for
scripts/process-time.py and scripts/benchmark_targets.py."""
import resource
import subprocess
import time


def process_times(command, runs):
    """Run `command` `runs` times, its output discarded; return (CPU seconds, wall seconds), one of
    each per run."""
    cpu, wall = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        wall.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append((after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
    return cpu, wall
