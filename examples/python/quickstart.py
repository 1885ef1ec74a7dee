"""visforce from Python in a few lines: load a scenario, run it, change a gain, run again, plot.

    python3 examples/python/quickstart.py [figure.png]
"""

import os
import pathlib
import sys

import matplotlib

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")  # a file, not a window
import matplotlib.pyplot as plt

import visforce

scenarios = pathlib.Path(__file__).resolve().parents[2] / "scenarios"
out = sys.argv[1] if len(sys.argv) > 1 else "quickstart.png"

sc = visforce.Scenario.load(scenarios / "paper_stability.yaml")
print(sc.name, "with K_p =", sc["controller.K_p"])
first = visforce.run(sc)

faster = sc.with_overrides({"controller.K_p": [5.0, 2.5]})
second = visforce.run(faster)

fig, (force, image) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
for run, label in ((first, f"K_p = {sc['controller.K_p']}"), (second, f"K_p = {faster['controller.K_p']}")):
    force.plot(run.t, run.Fx, label=label)
    image.plot(run.t, run.cy, label=label)
    print(f"{label}: final F_ex = {run.Fx[-1]:.6f} N, c_ey = {run.cy[-1]:.3g} px, {run.status}")
force.axhline(sc["controller.desired_force"], color="gray", lw=0.8, ls="--")
force.set_ylabel("F_ex [N]")
image.set_ylabel("c_ey [px]")
image.set_xlabel("t [s]")
image.set_xlim(0, 3)  # the transient; both have settled long before the end
force.legend()
fig.tight_layout()
fig.savefig(out, dpi=100)
print("->", out)
