"""A gain study: Gain A (Sec. IV-B) over a 5 x 5 grid of K_p, all runs in parallel in C++ with
run_many, and the empirical L2 gain sqrt(int |z|^2 / int |w|^2) of each as a heat map.

    python3 examples/python/gain_study.py [figure.png]
"""

import os
import pathlib
import sys

import matplotlib
import numpy as np

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")  # a file, not a window
import matplotlib.pyplot as plt

import visforce

scenarios = pathlib.Path(__file__).resolve().parents[2] / "scenarios"
out = sys.argv[1] if len(sys.argv) > 1 else "gain_study.png"

base = visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml")
K_p1 = np.geomspace(10, 160, 5)  # the paper's Gain A has K_p = (80, 40)
K_p2 = np.geomspace(5, 80, 5)
grid = [base.with_overrides({"controller.K_p": [k1, k2]}) for k2 in K_p2 for k1 in K_p1]

runs = visforce.run_many(grid)  # every core; the results do not depend on how many
gain = np.array([r.summary["empirical_l2_gain"] for r in runs]).reshape(len(K_p2), len(K_p1))
print(f"{len(runs)} runs; empirical L2 gain from {gain.min():.3g} to {gain.max():.3g}, "
      f"Gain A's gamma (analysis.gamma) = {base['analysis.gamma']}")

fig, ax = plt.subplots(figsize=(6, 5))
image = ax.imshow(gain, origin="lower", cmap="viridis")  # cell (i, j): K_p = (K_p1[j], K_p2[i])
for i in range(len(K_p2)):
    for j in range(len(K_p1)):
        light = gain[i, j] > (gain.min() + gain.max()) / 2
        ax.text(j, i, f"{gain[i, j]:.3g}", ha="center", va="center", color="k" if light else "w", fontsize=8)
ax.set_xticks(range(len(K_p1)), [f"{k:g}" for k in K_p1])
ax.set_yticks(range(len(K_p2)), [f"{k:g}" for k in K_p2])
ax.set_xlabel("K_p[0]")
ax.set_ylabel("K_p[1]")
ax.set_title(f"{base.name}: empirical L2 gain\n(the paper's Gain A: K_p = (80, 40))")
fig.colorbar(image, ax=ax, label="sqrt(int |z|^2 / int |w|^2)")
fig.tight_layout()
fig.savefig(out, dpi=100)
print("->", out)
