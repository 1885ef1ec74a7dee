"""examples/python/: each example runs as a user would run it and writes its figure as a PNG."""

import os
import subprocess
import sys

import pytest

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("example", ["quickstart", "gain_study", "own_loop"])
def test_the_example_writes_its_figure(example, source, tmp_path):
    figure = tmp_path / f"{example}.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, str(source / "examples" / "python" / f"{example}.py"), str(figure)],
                          capture_output=True, text=True, cwd=tmp_path, env=env)
    assert done.returncode == 0, done.stderr
    data = figure.read_bytes()
    assert data.startswith(PNG_SIGNATURE)
    assert len(data) > 10_000  # a plotted figure, not an empty canvas (an empty 700x500 PNG is ~5 kB)
