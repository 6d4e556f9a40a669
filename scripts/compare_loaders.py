#!/usr/bin/env python3
"""Differential check of two surge builds' loaders: applies 1-6 random edits (bytes that YAML gives a
meaning, inserted, replaced or deleted) to the shipped networks and the invalid-input cases, runs
`surge check` of both binaries on each edited file and counts the files whose exit code or report
differs, by whether each binary's report was a YAML syntax error. docs/performance.md quotes it for
the loader's change from yaml-cpp to libyaml:

    /usr/bin/python3 scripts/compare_loaders.py --old /tmp/old/surge --new build/surge --files 1200 --seed 1616

Writes each differing file to --keep (a directory) when given, to look at.
"""
import argparse
import glob
import pathlib
import random
import subprocess
import tempfile

SOURCE = pathlib.Path(__file__).resolve().parent.parent
REPLACEMENTS = b'{}[]:,-#&*!|>\'"\n\t ?%@`\x00\xc3\xa9'
INSERTIONS = [b'&a ', b'*a', b'- ', b'\n  ', b': ', b'? ', b'---\n', b'[', b'{', b'"', b"'", b'~', b'null', b' # c\n']


def edited(text: bytes, rng: random.Random) -> bytes:
    data = bytearray(text)
    for _ in range(rng.randint(1, 6)):
        choice, position = rng.random(), rng.randrange(len(data)) if data else 0
        if choice < 0.4 and data:
            data[position] = rng.choice(REPLACEMENTS)
        elif choice < 0.7:
            data[position:position] = rng.choice(INSERTIONS)
        elif data:
            del data[position:position + rng.randint(1, 20)]
    return bytes(data)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--old", required=True, help="the surge binary to compare against")
    parser.add_argument("--new", required=True, help="the surge binary under test")
    parser.add_argument("--files", type=int, default=1200, help="edited files to check (default 1200)")
    parser.add_argument("--seed", type=int, default=1616)
    parser.add_argument("--keep", help="directory for the files whose reports differ")
    arguments = parser.parse_args()
    rng = random.Random(arguments.seed)
    sources = sorted(glob.glob(str(SOURCE / "networks" / "*.yaml")) + glob.glob(str(SOURCE / "tests" / "invalid" / "cases" / "*.yaml")))
    kinds: dict = {}
    with tempfile.TemporaryDirectory() as directory:
        path = pathlib.Path(directory) / "edited.yaml"
        for index in range(arguments.files):
            text = edited(pathlib.Path(rng.choice(sources)).read_bytes(), rng)
            path.write_bytes(text)
            old = subprocess.run([arguments.old, "check", str(path)], capture_output=True)
            new = subprocess.run([arguments.new, "check", str(path)], capture_output=True)
            if (old.returncode, old.stdout, old.stderr) == (new.returncode, new.stdout, new.stderr):
                continue
            kind = (f"exit {old.returncode} -> {new.returncode}",
                    "old: syntax error" if b"YAML syntax error" in old.stderr else "old: other report",
                    "new: syntax error" if b"YAML syntax error" in new.stderr else "new: other report")
            kinds[kind] = kinds.get(kind, 0) + 1
            if arguments.keep:
                pathlib.Path(arguments.keep).mkdir(parents=True, exist_ok=True)
                (pathlib.Path(arguments.keep) / f"differs_{arguments.seed}_{index}.yaml").write_bytes(text)
    print(f"{arguments.files} edited files, {sum(kinds.values())} reports differ")
    for kind, count in sorted(kinds.items()):
        print(f"  {count:5d}  {', '.join(kind)}")


if __name__ == "__main__":
    main()
