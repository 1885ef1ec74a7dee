#!/usr/bin/env python3
"""README.md shows each script of examples/slurm/ in a code block: it must be the file, byte for byte
(`make test-slurm` submits the files, so what the README shows is what was tested)."""
import argparse
import pathlib
import re
import sys


def code_blocks(text):
    return [m.group(1) for m in re.finditer(r"^```[a-z]*\n(.*?)^```$", text, re.M | re.S)]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", type=pathlib.Path, required=True)
    root = parser.parse_args().root
    blocks = code_blocks((root / "README.md").read_text(encoding="utf-8"))
    scripts = sorted((root / "examples" / "slurm").glob("*.sh"))
    if not scripts:
        print("no scripts in examples/slurm/", file=sys.stderr)
        return 1
    missing = [s for s in scripts if s.read_text(encoding="utf-8") not in blocks]
    for s in missing:
        print(f"README.md has no code block identical to {s.relative_to(root)}: copy the file into it",
              file=sys.stderr)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
