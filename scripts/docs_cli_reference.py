#!/usr/bin/env python3
"""The manual's command-line reference: `visforce --help` and each command's --help, verbatim.

    docs_cli_reference.py VISFORCE > cli.md

The commands are read from the top-level help, so a new command appears without an edit here.
"""
import re
import subprocess
import sys


def help_text(cli, *args):
    done = subprocess.run([cli, *args, "--help"], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"docs_cli_reference: `{' '.join(['visforce', *args])} --help` exited {done.returncode}: {done.stderr}")
    # CLI11 prints the program as it was invoked; the reference names it as a user types it.
    return done.stdout.rstrip("\n").replace(cli, "visforce")


def commands(top):
    """The SUBCOMMANDS block of CLI11's help: one `  name  description` line each."""
    block = re.split(r"^SUBCOMMANDS:$", top, maxsplit=1, flags=re.M | re.I)
    if len(block) != 2:
        sys.exit("docs_cli_reference: `visforce --help` lists no SUBCOMMANDS")
    return [m.group(1) for m in re.finditer(r"^\s{2}([a-z][a-z0-9-]*)\s", block[1], re.M)]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    cli = sys.argv[1]
    top = help_text(cli)
    names = commands(top)
    print("# Command-line reference\n")
    print("Each command's `--help`, as this version prints it; [the command line](../command-line.md) tells")
    print("what they share, their exit statuses and their progress output.\n")
    print("## visforce\n\n```text\n" + top + "\n```\n")
    for name in names:
        print(f"## visforce {name}\n\n```text\n" + help_text(cli, name) + "\n```\n")


if __name__ == "__main__":
    main()
