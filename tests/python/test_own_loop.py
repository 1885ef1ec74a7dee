"""The controller from Python in a hand-written loop: semi-implicit Euler around TwoLinkArm, Wall
and Camera reaches the equilibrium of the C++ simulation (visforce.run) of paper_stability."""

import numpy as np
import pytest

import visforce


def own_loop(sc, dt, duration, record_at=()):
    """Symplectic Euler on (3): q̇ ← q̇ + dt q̈(q, q̇, t), then q ← q + dt q̇. Returns the state at
    `duration` and {t: (q, F_x, c_y)} at the times of record_at (multiples of dt)."""
    arm, wall, cam = (block.from_scenario(sc) for block in (visforce.TwoLinkArm, visforce.Wall, visforce.Camera))
    ctrl = visforce.PassivityController(sc)
    assert sc["target.motion"] == "static"
    p_wo = np.array(sc["target.position"])
    q, dq = np.array(sc["initial.q"]), np.array(sc["initial.dq"])
    steps = round(duration / dt)
    record = {round(t / dt): t for t in record_at}
    samples = {}
    for k in range(steps + 1):
        t = k * dt
        p_wc = arm.end_effector(q)
        F = wall.force(p_wc)  # (8)
        f = cam.image(q[0] + q[1], p_wc, p_wo)  # (4)
        if k in record:
            samples[record[k]] = (q.copy(), F[0], cam.virtual_image(q[0] + q[1], f)[1])
        if k == steps:
            return q, dq, F, f, samples
        tau = ctrl.update(q, dq, force=F, image=f, t=t)
        dq = dq + dt * arm.forward_dynamics(q, dq, tau + arm.jacobian(q).T @ F)  # (3), no disturbance
        q = q + dt * dq


@pytest.fixture(scope="module")
def stability(scenarios):
    sc = visforce.Scenario.load(scenarios / "paper_stability.yaml")
    assert "disturbance" not in sc  # the loop below has no d of (3)
    return sc, visforce.run(sc)


def test_own_loop_reaches_the_equilibrium_of_run(stability):
    sc, run = stability
    final = run.summary["final"]
    T = final["t"]
    q, dq, F, f, _ = own_loop(sc, 1e-4, T)
    # A fixed point of the Euler map has q̇ = 0 and q̈ = 0: it is an equilibrium of the ODE itself, so
    # the step does not move the equilibrium. What is left at t = 10 s is the transient's remainder
    # (the run's ξ and s are ~1e-11 there) and rounding: 1e-9 is far above both and far below any
    # other equilibrium (F_dx = 18 N moves x by 0.09 m).
    np.testing.assert_allclose(q, final["q"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(q, run.q[-1], rtol=0, atol=1e-9)
    assert np.abs(dq).max() < 1e-9
    c_y = visforce.Camera.virtual_image(q[0] + q[1], f)[1]
    assert F[0] == pytest.approx(sc["controller.desired_force"], abs=1e-7)  # k_ex · 1e-9 m, with margin
    assert c_y == pytest.approx(sc["controller.desired_image"], abs=1e-5)  # λ/z_wo = 2000 px/m · 1e-9 m


def test_own_loop_converges_to_run_at_first_order(stability):
    sc, run = stability
    t = 0.5  # mid-transient: q̇ is still ~0.4 rad/s and c_y −45 px
    i = int(np.argmin(np.abs(run.t - t)))
    assert run.t[i] == pytest.approx(t, abs=1e-12)
    errors = []
    for dt in (2e-4, 1e-4):
        _, _, _, _, samples = own_loop(sc, dt, t, record_at=(t,))
        q, F_x, c_y = samples[t]
        errors.append(np.array([*np.abs(q - run.q[i]), abs(F_x - run.Fx[i]), abs(c_y - run.cy[i])]))
    # The run integrates to rtol 1e-9, a thousand times below Euler's error at these steps, so the
    # difference is the Euler loop's own global error, first order: halving the step halves it
    # (measured ratios 0.50-0.52 for every quantity; 0.4-0.6 excludes zeroth and second order).
    ratio = errors[1] / errors[0]
    assert np.all((ratio > 0.4) & (ratio < 0.6)), ratio
    # And it is small: ~1e-3 rad and ~1 px at dt = 1e-4 s, against a transient of 2.5 rad and 1300 px.
    assert errors[1][:2].max() < 3e-3 and errors[1][3] < 3.0
