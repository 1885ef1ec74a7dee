"""The C++ API's names in Python, and the old names refused with the new one (visforce/_renamed.py)."""

import pathlib
import re

import numpy as np
import pytest

import visforce
from visforce import _renamed

Q, DQ = np.array([1.4, -1.2]), np.array([0.3, -0.7])


def cxx_methods(header: pathlib.Path, cls: str):
    """The member functions a C++ header declares in `class cls { ... };` (names only)."""
    text = header.read_text()
    body = text[text.index(f"class {cls} {{"):]
    body = body[: body.index("\n};")]
    return set(re.findall(r"^\s+(?:static\s+)?[\w:<>, ]+?[\s&*]+(\w+)\(", body, re.M))


@pytest.mark.parametrize(
    "cls, header",
    [("TwoLinkArm", "arm.hpp"), ("Camera", "camera.hpp"), ("Wall", "wall.hpp"), ("PassivityController", "controller.hpp")],
)
def test_every_public_method_has_a_cxx_name(source, cls, header):
    # Python's names are the header's, besides what only Python has: from_scenario (C++ takes the
    # scenario's parameter struct instead), output (C++'s update(m, out)), and target_velocity,
    # C++'s parameters().target_velocity.
    python_only = {"from_scenario", "output", "target_velocity"}
    declared = cxx_methods(source / "include" / "visforce" / "core" / header, cls)
    bound = {n for n in dir(getattr(visforce, cls)) if not n.startswith("_")}
    assert bound - python_only <= declared, sorted(bound - python_only - declared)


@pytest.mark.parametrize("old, new", sorted(_renamed.ATTRIBUTES["TwoLinkArm"].items()))
def test_old_arm_methods_are_refused_naming_the_new(old, new):
    arm = visforce.TwoLinkArm()
    with pytest.raises(AttributeError, match=f"^visforce: TwoLinkArm.{old} was renamed {new}$"):
        getattr(arm, old)
    assert callable(getattr(arm, new))


def test_the_arms_dynamics_under_their_cxx_names():
    # M, C and g of (1) written out for the paper's arm (l = 0.3, m = 1, lc = 0.15, I = 0.0075),
    # with gravity, as an independent check of the renamed methods.
    arm = visforce.TwoLinkArm(gravity=9.81)
    l1, lc1, lc2, m, inertia, g0 = 0.3, 0.15, 0.15, 1.0, 0.0075, 9.81
    q1, q2 = Q
    c2, s2 = np.cos(q2), np.sin(q2)
    a1 = m * lc1**2 + m * (l1**2 + lc2**2) + 2 * inertia
    a2, a3 = m * l1 * lc2, m * lc2**2 + inertia
    M = np.array([[a1 + 2 * a2 * c2, a3 + a2 * c2], [a3 + a2 * c2, a3]])
    h = -a2 * s2
    C = np.array([[h * DQ[1], h * (DQ[0] + DQ[1])], [-h * DQ[0], 0.0]])
    g = g0 * np.array([(m * lc1 + m * l1) * np.cos(q1) + m * lc2 * np.cos(q1 + q2), m * lc2 * np.cos(q1 + q2)])
    # Rounding of terms of size 1 only.
    np.testing.assert_allclose(arm.mass_matrix(Q), M, atol=1e-14)
    np.testing.assert_allclose(arm.coriolis(Q, DQ), C, atol=1e-14)
    np.testing.assert_allclose(arm.gravity(Q), g, atol=1e-13)


def test_unknown_attributes_keep_pythons_message():
    with pytest.raises(AttributeError, match="'TwoLinkArm' object has no attribute 'mass'"):
        visforce.TwoLinkArm().mass
    with pytest.raises(AttributeError, match="^module 'visforce' has no attribute 'nothing'$"):
        visforce.nothing
    with pytest.raises(AttributeError, match="^visforce: visforce.MarginsResult was renamed MarginsReport$"):
        visforce.MarginsResult


@pytest.mark.parametrize("method", ["update", "output"])
def test_old_keywords_are_refused_naming_the_new(method):
    ctrl = visforce.PassivityController()
    call = getattr(ctrl, method)
    F, f = [18.0, 0.0], [0.0, 0.0]
    with pytest.raises(TypeError, match=f"^visforce: PassivityController.{method}'s keyword F was renamed force$"):
        call(Q, DQ, F=F, f=f, t=0.0)
    with pytest.raises(TypeError, match=f"^visforce: PassivityController.{method}'s keyword f was renamed image$"):
        call(Q, DQ, force=F, f=f, t=0.0)
    # The new keywords, and positions, give the same torque.
    by_name = call(Q, DQ, force=F, image=f, t=0.0)
    by_position = call(Q, DQ, F, f, 0.0)
    tau = lambda r: r["tau"] if isinstance(r, dict) else r  # noqa: E731
    np.testing.assert_array_equal(tau(by_name), tau(by_position))


def test_other_bad_calls_keep_pybind11s_message():
    ctrl = visforce.PassivityController()
    with pytest.raises(TypeError, match=r"update\(\): incompatible function arguments"):
        ctrl.update(Q, DQ)
    with pytest.raises(TypeError, match=r"output\(\): incompatible function arguments"):
        ctrl.output(Q, DQ, [0, 0], [0, 0], 0.0, force=[0, 0])


def test_the_wrapped_methods_look_like_methods():
    cls = visforce.PassivityController
    # help() shows pybind11's one signature, with the new names, and the method's own text.
    assert cls.update.__doc__.startswith("update(self: visforce._visforce.PassivityController, q: Vector2, dq: Vector2, force:")
    assert "(19)" in cls.update.__doc__ and cls.update.__name__ == "update"
    # Bound, unbound and stored: the same call.
    ctrl = cls()
    bound = ctrl.output
    args = (Q, DQ, [18.0, 0.0], [0.0, 0.0], 0.0)
    np.testing.assert_array_equal(bound(*args)["tau"], cls.output(ctrl, *args)["tau"])
    np.testing.assert_array_equal(ctrl.update(*args), cls.update(ctrl, *args))


def test_results_are_records_not_dicts(scenarios):
    cert = visforce.certify(scenarios / "paper_l2_gain_a.yaml", worst_case=False)
    with pytest.raises(TypeError, match=r"Certificate is a record, no longer a dict: .*to_dict\(\)\['loops'\]"):
        cert["loops"]
