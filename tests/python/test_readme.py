"""The README's Python runs as shown, from the repository's root, and prints what it says it does."""

import re
import subprocess
import sys


def test_the_readme_python_runs(source):
    block = re.search(r"```python\n(.*?)```", (source / "README.md").read_text(encoding="utf-8"), re.S).group(1)
    done = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True, cwd=source)
    assert done.returncode == 0, done.stderr
    first, cert = done.stdout.splitlines()[:2]
    status, force, image = first.split()
    # Sec. IV-A ends pressing with the paper's F_dx = 18 N and the image error gone; 1e-9 N and 1e-6 px
    # are far above the run's 1e-12-level final errors and far below anything a broken loop reaches.
    assert status == "ok" and abs(float(force) - 18.0) < 1e-9 and abs(float(image)) < 1e-6
    assert cert.startswith("<visforce.Certificate 'paper_l2_gain_a'")
