"""What the Python tests share: the source tree, the command line, and a run of it."""

import json
import os
import pathlib
import subprocess

import pytest

# The tree this file is in (tests/python/ of it), unless ctest says where it is.
SOURCE = pathlib.Path(os.environ.get("VISFORCE_SOURCE_DIR") or pathlib.Path(__file__).resolve().parent.parent.parent)
CLI = os.environ.get("VISFORCE_CLI", str(SOURCE / "build" / "visforce"))


@pytest.fixture(scope="session")
def source() -> pathlib.Path:
    """The source tree (scenarios/, sweeps/, examples/)."""
    return SOURCE


@pytest.fixture(scope="session")
def scenarios(source) -> pathlib.Path:
    return source / "scenarios"


def run_cli(*args, check=True, cwd=None) -> subprocess.CompletedProcess:
    """`visforce ARGS...` of this build; its output as text."""
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, check=check, cwd=cwd)


def read_csv_exact(path):
    """A CSV of visforce's as {column: list of float}, each value read back with float() (exact for
    the 17-digit text visforce writes), and an empty field as None."""
    lines = pathlib.Path(path).read_text().splitlines()
    header = lines[0].split(",")
    columns = {name: [] for name in header}
    for line in lines[1:]:
        for name, text in zip(header, line.split(",")):
            columns[name].append(float(text) if text != "" else None)
    return columns


def read_json(path):
    return json.loads(pathlib.Path(path).read_text())
