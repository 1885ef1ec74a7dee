"""The controller in a loop of your own: visforce's PassivityController, arm, wall and camera stepped
by a plain semi-implicit Euler loop in Python, next to the library's own simulation of the same
scenario.

    python3 examples/python/own_loop.py [figure.png]
"""

import os
import pathlib
import sys

import matplotlib
import numpy as np

import visforce

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")  # a PNG is all we make; no display needed
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "own_loop.png"
sc = visforce.Scenario.load(pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "paper_stability.yaml")

# The plant and the controller, as the scenario describes them.
arm = visforce.TwoLinkArm.from_scenario(sc)
wall = visforce.Wall.from_scenario(sc)
camera = visforce.Camera.from_scenario(sc)
controller = visforce.PassivityController(sc)
p_wo = np.array(sc["target.position"])  # a static target

dt, duration = 1e-4, 3.0
q, dq = np.array(sc["initial.q"]), np.array(sc["initial.dq"])
t_log, Fx_log, cy_log = [], [], []
for k in range(round(duration / dt) + 1):
    t = k * dt
    # What the sensors give: the contact force (8) and the target's image (4).
    p_wc = arm.end_effector(q)
    F = wall.force(p_wc)
    f = camera.image(q[0] + q[1], p_wc, p_wo)
    t_log.append(t)
    Fx_log.append(F[0])
    cy_log.append(camera.virtual_image(q[0] + q[1], f)[1])  # c = R(θ) f (7)
    # The control law (19), then the arm's dynamics (3) with the wall's force on the end-effector.
    tau = controller.update(q, dq, force=F, image=f, t=t)
    ddq = arm.forward_dynamics(q, dq, tau + arm.jacobian(q).T @ F)
    dq = dq + dt * ddq  # semi-implicit Euler: the new velocity moves the angles
    q = q + dt * dq

reference = visforce.run(sc)  # the library's own loop (dopri5), for comparison
shown = reference.t <= duration

fig, (ax_f, ax_c) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
ax_f.plot(reference.t[shown], reference.Fx[shown], "k-", lw=3, alpha=0.3, label="visforce.run")
ax_f.plot(t_log, Fx_log, "C0-", label=f"own loop, dt = {dt:g} s")
ax_f.axhline(sc["controller.desired_force"], color="gray", ls=":", label="$F_{dx}$")
ax_f.set_ylabel("$F_x$ [N]")
ax_f.legend()
ax_c.plot(reference.t[shown], reference.cy[shown], "k-", lw=3, alpha=0.3)
ax_c.plot(t_log, cy_log, "C1-")
ax_c.axhline(sc["controller.desired_image"], color="gray", ls=":")
ax_c.set_ylabel("$c_y$ [px]")
ax_c.set_xlabel("t [s]")
fig.suptitle("PassivityController in a Python loop (paper_stability)")
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"F_x = {Fx_log[-1]:.6f} N, c_y = {cy_log[-1]:.3g} px at t = {duration} s; figure: {out}")
