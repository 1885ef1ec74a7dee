"""The building blocks (TwoLinkArm, Camera, Wall, PassivityController) against the paper: finite
differences, Properties 1-2, (4)-(8), and (19) with (26) evaluated here from the paper's formulas."""

import math

import numpy as np
import pytest

import visforce

RNG_SEED = 14


def states(n, seed=RNG_SEED):
    """n random (q, dq) away from the singular q2 = 0, pi (Assumption 1)."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = np.array([rng.uniform(-math.pi, math.pi), rng.uniform(0.3, 2.8) * rng.choice([-1, 1])])
        yield q, rng.uniform(-2.0, 2.0, 2)


# A non-default arm with gravity, so that no term vanishes by symmetry or by g = 0.
ARM = visforce.TwoLinkArm(lengths=(0.35, 0.25), masses=(1.3, 0.7), com=(0.2, 0.1), inertia=(0.011, 0.004), gravity=9.81)

# Central differences with step h: truncation O(h^2) times a third derivative of order 1, rounding
# about 1e-16/h; h = 1e-5 puts both near 1e-10, so 1e-8 is a safe bound that a wrong term still breaks.
H = 1e-5
FD_TOL = 1e-8


def central(fun, x, direction, h=H):
    return (fun(x + h * direction) - fun(x - h * direction)) / (2 * h)


# --- TwoLinkArm ------------------------------------------------------------------------------------


def test_arm_defaults_and_parameters(scenarios):
    assert visforce.TwoLinkArm().parameters == {
        "lengths": [0.3, 0.3], "masses": [1.0, 1.0], "com": [0.15, 0.15], "inertia": [0.0075, 0.0075], "gravity": 0.0}
    sc = visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"arm.masses[1]": 2.5})
    assert visforce.TwoLinkArm.from_scenario(sc).parameters["masses"] == [1.0, 2.5]
    assert visforce.TwoLinkArm.from_scenario(scenarios / "paper_stability.yaml").parameters["masses"] == [1.0, 1.0]
    assert ARM.parameters["gravity"] == 9.81


def test_mass_matrix_symmetric_positive_definite():
    # Property 1.
    for q, _ in states(50):
        M = ARM.mass_matrix(q)
        assert M.shape == (2, 2) and M.dtype == np.float64
        assert M[0, 1] == M[1, 0]
        assert np.all(np.linalg.eigvalsh(M) > 0)


def test_skew_symmetry_and_coriolis_from_lagrange():
    for q, dq in states(50):
        # Ṁ along q̇ by central differences of M.
        dM = central(ARM.mass_matrix, q, dq)
        N = dM - 2 * ARM.coriolis(q, dq)
        # Property 2: Ṁ − 2C skew-symmetric.
        np.testing.assert_allclose(N + N.T, 0, atol=FD_TOL)
        # C q̇ from Lagrange's equations, Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q: fixes C q̇, not only its skew part.
        grad_T = np.array([central(lambda x: dq @ ARM.mass_matrix(x) @ dq, q, e) for e in np.eye(2)])
        np.testing.assert_allclose(ARM.coriolis(q, dq) @ dq, dM @ dq - 0.5 * grad_T, atol=FD_TOL)


def test_gravity_is_the_gradient_of_the_potential():
    for q, _ in states(20):
        grad = np.array([central(ARM.potential_energy, q, e) for e in np.eye(2)])
        np.testing.assert_allclose(ARM.gravity(q), grad, atol=FD_TOL)
    assert np.all(visforce.TwoLinkArm().gravity([0.3, 0.4]) == 0)


def test_jacobian_and_its_derivative_by_finite_differences():
    for q, dq in states(50):
        J = ARM.jacobian(q)
        for i, e in enumerate(np.eye(2)):
            np.testing.assert_allclose(J[:, i], central(ARM.end_effector, q, e), atol=FD_TOL)
        np.testing.assert_allclose(ARM.jacobian_derivative(q, dq), central(ARM.jacobian, q, dq), atol=FD_TOL)
        # det J_p = l1 l2 sin q2 (Assumption 1's singularities at sin q2 = 0).
        assert ARM.jacobian_determinant(q) == pytest.approx(np.linalg.det(J), rel=1e-12)
        assert ARM.jacobian_determinant(q) == pytest.approx(0.35 * 0.25 * math.sin(q[1]), rel=1e-12)


def test_end_effector_is_the_forward_kinematics():
    q = np.array([0.4, -1.1])
    expected = [0.35 * math.cos(0.4) + 0.25 * math.cos(-0.7), 0.35 * math.sin(0.4) + 0.25 * math.sin(-0.7)]
    np.testing.assert_allclose(ARM.end_effector(q), expected, rtol=1e-15, atol=1e-16)


def test_energies_and_forward_dynamics():
    rng = np.random.default_rng(RNG_SEED)
    for q, dq in states(50):
        assert ARM.kinetic_energy(q, dq) == pytest.approx(0.5 * dq @ ARM.mass_matrix(q) @ dq, rel=1e-13)
        tau = rng.uniform(-3, 3, 2)
        ddq = ARM.forward_dynamics(q, dq, tau)
        # (1)/(3): M q̈ + C q̇ + g = τ_total; relative to the largest term, at rounding level.
        lhs = ARM.mass_matrix(q) @ ddq + ARM.coriolis(q, dq) @ dq + ARM.gravity(q)
        scale = np.abs(ARM.mass_matrix(q) @ ddq).max() + np.abs(ARM.gravity(q)).max() + np.abs(tau).max()
        np.testing.assert_allclose(lhs, tau, atol=1e-13 * scale)


# --- Camera ------------------------------------------------------------------------------------------


def rotation(theta):
    return np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])


def test_camera_image_against_equation_4():
    cam = visforce.Camera(focal_length=800.0, depth=0.4)
    assert cam.scale == 2000.0
    theta, p_wc, p_wo = 0.7, np.array([0.31, 0.22]), np.array([0.35, 0.1])
    # (4): f = (λ/z_wo) Rᵀ(θ)(p_wo − p_wc), written out by hand.
    dx, dy = p_wo - p_wc
    c, s = math.cos(theta), math.sin(theta)
    expected = 2000.0 * np.array([c * dx + s * dy, -s * dx + c * dy])
    f = cam.image(theta, p_wc, p_wo)
    np.testing.assert_allclose(f, expected, rtol=1e-14)
    # (7): c = R(θ) f = (λ/z_wo)(p_wo − p_wc), the image in axes parallel to Σ_w.
    np.testing.assert_allclose(visforce.Camera.virtual_image(theta, f), 2000.0 * (p_wo - p_wc), rtol=1e-14)
    np.testing.assert_allclose(cam.virtual_image(theta, f), rotation(theta) @ f, rtol=1e-15)


def test_camera_image_rate_by_finite_differences():
    cam = visforce.Camera()
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(20):
        theta, dtheta = rng.uniform(-3, 3), rng.uniform(-2, 2)
        p_wc, dp_wc, p_wo, dp_wo = (rng.uniform(-0.5, 0.5, 2) for _ in range(4))

        def f_at(t):
            return cam.image(theta + t * dtheta, p_wc + t * dp_wc, p_wo + t * dp_wo)

        fd = (f_at(H) - f_at(-H)) / (2 * H)
        # The image is of order 1000 px, its derivatives too: the bound scales with it.
        np.testing.assert_allclose(cam.image_rate(theta, dtheta, f_at(0.0), dp_wc, dp_wo), fd, atol=1e-6)


def test_camera_pixels():
    cam = visforce.Camera(image_size=(640, 480))
    # (0, 0) is the centre of the top-left pixel: the principal point is ((W−1)/2, (H−1)/2).
    np.testing.assert_array_equal(cam.pixel([0.0, 0.0]), [319.5, 239.5])
    np.testing.assert_array_equal(cam.pixel([10.0, 20.0]), [329.5, 219.5])
    rng = np.random.default_rng(RNG_SEED)
    for f in rng.uniform(-300, 300, (20, 2)):
        np.testing.assert_allclose(cam.image_of_pixel(cam.pixel(f)), f, rtol=0, atol=1e-12)
    assert cam.in_image([319.0, -239.0]) and not cam.in_image([321.0, 0.0])
    assert visforce.Camera().in_image([1e6, 1e6])
    with pytest.raises(ValueError, match="image_size"):
        visforce.Camera().pixel([0.0, 0.0])
    assert cam.parameters == {"focal_length": 1000.0, "depth": 0.5, "image_size": [640.0, 480.0]}


# --- Wall -------------------------------------------------------------------------------------------


def test_wall_force_equation_8(scenarios):
    wall = visforce.Wall(stiffness=(250.0, 30.0), rest_point=(0.32, 0.05))
    p = np.array([0.35, 0.2])
    # (8): F = K_e (p_wc0 − p_wc); the bilateral wall also pulls (x > x0).
    np.testing.assert_allclose(wall.force(p), [250.0 * (0.32 - 0.35), 30.0 * (0.05 - 0.2)], rtol=1e-15)
    assert wall.penetration(p) == pytest.approx(-0.03, rel=1e-14) and wall.in_contact(p)
    one_sided = visforce.Wall(stiffness=(250.0, 30.0), rest_point=(0.32, 0.05), contact="unilateral")
    assert not one_sided.in_contact(p) and np.all(one_sided.force(p) == 0)
    assert one_sided.force([0.3, 0.05])[0] == pytest.approx(250.0 * 0.02, rel=1e-14)
    assert visforce.Wall.from_scenario(scenarios / "paper_l2_gain_a.yaml").parameters == {
        "stiffness": [200.0, 0.0], "rest_point": [0.39, 0.0], "contact": "bilateral"}
    with pytest.raises(ValueError, match="contact"):
        visforce.Wall(contact="sticky")
    with pytest.raises(ValueError, match=r"stiffness\[0\]"):
        visforce.Wall(stiffness=(0.0, 0.0))


# --- PassivityController ------------------------------------------------------------------------------


def reference_output(sc, q, dq, F, f, dp_wo):
    """(13), (18), (26), (20) and (19) written out from the paper, with the controller's model being
    the scenario's plant (arm, k_ex, λ/z_wo) and ṗ_wo given."""
    arm = visforce.TwoLinkArm.from_scenario(sc)
    k_ex = sc["wall.stiffness"][0]
    scale = sc["camera.focal_length"] / sc["camera.depth"]
    K_xi, K_p, K_Fc = (np.array(sc[f"controller.{k}"]) for k in ("K_xi", "K_p", "K_Fc"))
    theta = q[0] + q[1]
    c_y = math.sin(theta) * f[0] + math.cos(theta) * f[1]  # (7)
    s = np.array([F[0] - sc["controller.desired_force"], c_y - sc["controller.desired_image"]])  # (13)
    J, dJ = arm.jacobian(q), arm.jacobian_derivative(q, dq)
    dp_wc = J @ dq
    ds = np.array([-k_ex * dp_wc[0], scale * (dp_wo[1] - dp_wc[1])])  # (18)
    u_d = K_p * (J.T @ (K_Fc * s))  # (26)
    du_d = K_p * (dJ.T @ (K_Fc * s) + J.T @ (K_Fc * ds))
    xi = dq - u_d  # (20)
    u_xi = -K_xi * xi  # (26)
    M, C, g = arm.mass_matrix(q), arm.coriolis(q, dq), arm.gravity(q)
    tau = u_xi + J.T @ (K_Fc * s) + M @ du_d + C @ u_d + g - J.T @ F  # (19)
    return {"tau": tau, "s": s, "ds": ds, "xi": xi, "u_xi": u_xi, "u_d": u_d, "du_d": du_d}


def measurements(n, seed=RNG_SEED):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = np.array([rng.uniform(1.2, 1.9), rng.uniform(-2.5, -0.6)])
        yield q, rng.uniform(-1, 1, 2), np.array([rng.uniform(-5, 30), rng.uniform(-2, 2)]), rng.uniform(-300, 300, 2)


def assert_close_to(actual, expected):
    # The same formulas in another order: rounding only, relative to the largest term of each.
    for key, value in expected.items():
        np.testing.assert_allclose(actual[key], value, rtol=0, atol=1e-12 * max(1.0, np.abs(value).max()), err_msg=key)


@pytest.mark.parametrize("name", ["paper_stability", "paper_l2_gain_a"])
def test_update_is_equation_19_with_26(scenarios, name):
    sc = visforce.Scenario.load(scenarios / f"{name}.yaml")
    ctrl = visforce.PassivityController(sc)
    assert ctrl.target_velocity == "known"
    t = 1.0  # inside gain_a's motion interval [0, 2): ṗ_wo = (0, 0.05)
    dp_wo = np.array(sc["target.velocity"]) if sc["target.motion"] == "line" else np.zeros(2)
    for q, dq, F, f in measurements(30):
        out = ctrl.output(q, dq, F, f, t)
        assert set(out) == {"tau", "s", "ds", "xi", "u_xi", "u_d", "du_d"}
        assert_close_to(out, reference_output(sc, q, dq, F, f, dp_wo))
        np.testing.assert_array_equal(ctrl.update(q, dq, F, f, t), out["tau"])


def test_target_velocity_unknown_and_given(scenarios):
    sc = visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml")
    known = visforce.PassivityController(sc)
    unknown = visforce.PassivityController(sc, target_velocity="unknown")
    assert unknown.target_velocity == "unknown"
    for q, dq, F, f in measurements(10):
        assert_close_to(unknown.output(q, dq, F, f, 1.0), reference_output(sc, q, dq, F, f, np.zeros(2)))
        # ṗ_wo given to update() in place of the controller's own: the known loop's torque.
        given = unknown.output(q, dq, F, f, 1.0, dp_wo=[0.0, 0.05])
        assert_close_to(given, known.output(q, dq, F, f, 1.0))
        # Outside the motion interval the known target rests.
        np.testing.assert_array_equal(known.update(q, dq, F, f, 3.0), unknown.update(q, dq, F, f, 3.0))


def test_rates_are_the_time_derivatives_along_the_plant(scenarios):
    # ṡ (18) and u̇_d are the time derivatives of s and u_d along the plant when the controller's
    # model is the plant's and the target velocity is known: central differences along
    # q(t) = q + t q̇ (q̈ does not enter either) with the target on its line.
    sc = visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml")
    arm, wall, cam = (cls.from_scenario(sc) for cls in (visforce.TwoLinkArm, visforce.Wall, visforce.Camera))
    ctrl = visforce.PassivityController(sc)
    p0, v = np.array(sc["target.position"]), np.array(sc["target.velocity"])
    t0 = 1.0
    for q0, dq, _, _ in measurements(10):

        def out_at(h):
            q = q0 + h * dq
            p = arm.end_effector(q)
            return ctrl.output(q, dq, wall.force(p), cam.image(q[0] + q[1], p, p0 + (t0 + h) * v), t0 + h)

        now, ahead, behind = out_at(0.0), out_at(H), out_at(-H)
        for value, rate in (("s", "ds"), ("u_d", "du_d")):
            fd = (ahead[value] - behind[value]) / (2 * H)
            # Truncation h² times a third derivative and rounding ε|s|/h, both about 1e-10 of the
            # rate's size here (measured); 1e-8 leaves a margin that a missing term does not.
            np.testing.assert_allclose(now[rate], fd, atol=1e-8 * max(1.0, np.abs(fd).max()), err_msg=rate)


def test_explicit_controller_equals_the_scenarios(scenarios):
    sc = visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml", overrides={"arm.masses": [1.2, 0.8]})
    from_file = visforce.PassivityController(sc, target_velocity="unknown")
    explicit = visforce.PassivityController(
        arm=visforce.TwoLinkArm.from_scenario(sc), camera=visforce.Camera.from_scenario(sc),
        k_ex=sc["wall.stiffness"][0], desired_force=sc["controller.desired_force"],
        desired_image=sc["controller.desired_image"], K_xi=sc["controller.K_xi"], K_p=sc["controller.K_p"],
        K_Fc=sc["controller.K_Fc"])
    assert explicit.target_velocity == "unknown"
    assert explicit.parameters == from_file.parameters
    assert explicit.arm.parameters == visforce.TwoLinkArm.from_scenario(sc).parameters
    for q, dq, F, f in measurements(10):
        np.testing.assert_array_equal(explicit.update(q, dq, F, f, 0.0), from_file.update(q, dq, F, f, 0.0))


def test_overrides_and_defaults(scenarios):
    path = scenarios / "paper_stability.yaml"
    ctrl = visforce.PassivityController(path, K_p=(5, 2.5), K_Fc=np.array([3.0, 0.2]), desired_force=10,
                                        desired_image=4.0)
    assert ctrl.parameters == {
        "k_ex": 200.0, "camera_scale": 2000.0, "desired_force": 10.0, "desired_image": 4.0, "K_xi": [0.1, 0.1],
        "K_p": [5.0, 2.5], "K_Fc": [3.0, 0.2], "target_velocity": "known"}
    # The explicit form's defaults are the paper's Sec. IV-A controller, as the scenario's.
    paper = visforce.PassivityController(path, target_velocity="unknown")
    assert visforce.PassivityController().parameters == paper.parameters


# --- Arguments ------------------------------------------------------------------------------------


def test_every_real_form_of_a_vector_is_the_same():
    q = np.array([1.25, -0.5])
    expected = ARM.mass_matrix(q)
    big_endian = q.astype(">f8")
    strided = np.array([1.25, 99.0, -0.5])[::2]
    for form in ([1.25, -0.5], (1.25, -0.5), q.astype(np.float32), np.array([5, -2]) / 4, big_endian, strided,
                 [np.float64(1.25), np.float32(-0.5)], np.array([1.25, -0.5], dtype=np.longdouble)):
        np.testing.assert_array_equal(ARM.mass_matrix(form), expected)
    np.testing.assert_array_equal(ARM.mass_matrix(np.array([1, -2], dtype=np.int16)), ARM.mass_matrix([1.0, -2.0]))
    np.testing.assert_array_equal(ARM.mass_matrix([1, -2]), ARM.mass_matrix([1.0, -2.0]))


@pytest.mark.parametrize("bad, error, words", [
    (np.array([True, False]), TypeError, "dtype bool"),
    (np.array([1 + 2j, 0]), TypeError, "dtype complex128"),
    (np.array([1.0, 2.0], dtype=object), TypeError, "dtype object"),
    (np.array(["1", "2"]), TypeError, "dtype <U1"),
    ([1.0, "2"], TypeError, "dtype <U"),
    ([True, 2.0], TypeError, "bool"),
    (None, TypeError, "None"),
    ("12", TypeError, "str"),
    (np.zeros(3), ValueError, r"shape \(3,\)"),
    (np.zeros((2, 1)), ValueError, r"shape \(2, 1\)"),
    (np.zeros((2, 2)), ValueError, r"shape \(2, 2\)"),
    ([1.0], ValueError, r"shape \(1,\)"),
    (1.0, ValueError, r"shape \(\)"),
    ([[1.0, 2.0], [3.0]], ValueError, "cannot be read"),
    ([1.0, math.nan], ValueError, r"q\[1\] = nan"),
    (np.array([math.inf, 0.0]), ValueError, r"q\[0\] = inf"),
    ([10**400, 0], ValueError, "too large"),
])
def test_bad_vectors_raise_naming_the_argument(bad, error, words):
    with pytest.raises(error, match=words) as raised:
        ARM.mass_matrix(bad)
    assert str(raised.value).startswith("q")


def test_each_argument_is_named():
    ctrl = visforce.PassivityController()
    good = dict(q=[1.5, -1.5], dq=[0.0, 0.0], force=[0.0, 0.0], image=[0.0, 0.0], t=0.0)
    for name in ("q", "dq", "force", "image"):
        with pytest.raises(ValueError, match=f"^{name}: shape"):
            ctrl.update(**{**good, name: np.zeros(4)})
        with pytest.raises(TypeError, match=f"^{name}: an array of dtype bool"):
            ctrl.output(**{**good, name: np.ones(2, dtype=bool)})
    for bad, error in ((math.nan, ValueError), (True, TypeError), ("0", TypeError), (np.zeros(2), ValueError)):
        with pytest.raises(error, match="^t"):
            ctrl.update(**{**good, "t": bad})
    with pytest.raises(ValueError, match="^dp_wo"):
        ctrl.update(**good, dp_wo=[0.0, math.nan])
    # A numpy scalar and an int are times too.
    assert np.array_equal(ctrl.update(**{**good, "t": np.float32(0.0)}), ctrl.update(**{**good, "t": 0}))
    with pytest.raises(TypeError, match="theta"):
        visforce.Camera().image("0", [0, 0], [0, 0])


@pytest.mark.parametrize("gain", ["K_xi", "K_p", "K_Fc"])
@pytest.mark.parametrize("value", [math.nan, math.inf, 0.0, -1.0])
def test_bad_gains_are_refused_naming_them(scenarios, gain, value):
    with pytest.raises(ValueError, match=gain):
        visforce.PassivityController(scenarios / "paper_stability.yaml", **{gain: (1.0, value)})
    with pytest.raises(ValueError, match=gain):
        visforce.PassivityController(**{gain: (value, 1.0)})


def test_bad_constructions(scenarios):
    path = scenarios / "paper_stability.yaml"
    with pytest.raises(TypeError, match="Kp"):  # pybind11 lists both signatures and the keyword given
        visforce.PassivityController(path, Kp=(1, 1))
    with pytest.raises(TypeError):
        visforce.PassivityController(path, arm=visforce.TwoLinkArm())
    with pytest.raises(TypeError, match="scenario"):
        visforce.PassivityController(visforce.TwoLinkArm())
    with pytest.raises(ValueError, match="estimated"):
        visforce.PassivityController(path, target_velocity="estimated")
    with pytest.raises(ValueError, match="must be known | unknown"):
        visforce.PassivityController(path, target_velocity="guessed")
    # A scenario whose loop uses the observer is refused unless another target velocity is chosen.
    with pytest.raises(ValueError, match="estimated"):
        visforce.PassivityController(scenarios / "observer_30hz.yaml")
    unknown = visforce.PassivityController(scenarios / "observer_30hz.yaml", target_velocity="unknown")
    assert unknown.target_velocity == "unknown"
    with pytest.raises(ValueError, match="desired_force"):
        visforce.PassivityController(path, desired_force=math.nan)
    with pytest.raises(ValueError, match="k_ex"):
        visforce.PassivityController(k_ex=-1.0)
    with pytest.raises(visforce.ScenarioError):
        visforce.PassivityController(scenarios / "no_such_file.yaml")
    with pytest.raises(ValueError, match=r"arm.masses\[1\]"):
        visforce.TwoLinkArm(masses=(1.0, -1.0))
    with pytest.raises(ValueError, match=r"arm.com\[0\]"):
        visforce.TwoLinkArm(com=(0.5, 0.1))
    with pytest.raises(ValueError, match="^gravity = nan"):
        visforce.TwoLinkArm(gravity=math.nan)
    with pytest.raises(ValueError, match="camera.depth"):
        visforce.Camera(depth=0.0)
    with pytest.raises(TypeError, match="lengths"):
        visforce.TwoLinkArm(lengths=np.array([1, 0], dtype=bool))


def test_results_are_new_float64_arrays():
    q = np.array([1.0, -1.0])
    a, b = ARM.mass_matrix(q), ARM.mass_matrix(q)
    assert a is not b and a.flags.writeable and a.flags.c_contiguous and a.dtype == np.float64
    a[0, 0] = 0.0
    assert ARM.mass_matrix(q)[0, 0] != 0.0
    tau = visforce.PassivityController().update(q, q, q, q, 0.0)
    assert tau.shape == (2,) and tau.dtype == np.float64


def test_help_is_useful():
    for cls in (visforce.TwoLinkArm, visforce.Camera, visforce.Wall, visforce.PassivityController):
        assert cls.__doc__ and len(cls.__doc__) > 200
        for name in dir(cls):
            if not name.startswith("_"):
                assert getattr(cls, name).__doc__, f"{cls.__name__}.{name}"
    assert "(19)" in visforce.PassivityController.update.__doc__
    assert "(4)" in visforce.Camera.image.__doc__ and "(8)" in visforce.Wall.force.__doc__


class _Unreadable:
    def __array__(self, dtype=None):
        raise RuntimeError("no array here")


JUNK = [None, "x", b"xy", 1 + 2j, True, math.nan, 10**400, [], [1], [1, 2, 3], [[1, 2], [3, 4]], [[1, 2], [3]], {},
        {1: 2, 3: 4}, object(), np.array(1.0), np.zeros(0), np.zeros((2, 0)), np.array([math.nan, 1.0]),
        np.array(["a", "b"]), np.array([1, 2], dtype="M8[s]"), memoryview(b"ab"), iter([1.0, 2.0]), range(2),
        np.float64(1.0), np.array([1.0, 2.0])[:, None], _Unreadable(), [np.bool_(True), 1.0], (1.0, None)]


def test_junk_in_any_argument_raises_never_crashes():
    # Every argument of every call, each junk value in turn: an exception of the object's own (the
    # RuntimeError of _Unreadable) or TypeError/ValueError, or a result when the junk is a valid
    # vector (range(2)); never a crash of the interpreter, which would end this test with no report.
    ctrl, cam, wall = visforce.PassivityController(), visforce.Camera(image_size=(64, 48)), visforce.Wall()
    v = [1.5, -1.5]
    calls = [(ARM.mass_matrix, [v]), (ARM.coriolis, [v, v]), (ARM.forward_dynamics, [v, v, v]), (ARM.kinetic_energy, [v, v]),
             (cam.image, [0.1, v, v]), (cam.image_rate, [0.1, 0.2, v, v, v]), (cam.pixel, [v]),
             (wall.force, [v]), (ctrl.update, [v, v, v, v, 0.0]), (ctrl.output, [v, v, v, v, 0.0, v])]
    for call, args in calls:
        for i in range(len(args)):
            for junk in JUNK:
                try:
                    call(*args[:i], junk, *args[i + 1:])
                except (TypeError, ValueError):
                    pass
                except RuntimeError as e:
                    assert "no array here" in str(e)
    for junk in JUNK:
        for make in (lambda x: visforce.TwoLinkArm(masses=x), lambda x: visforce.Camera(depth=x),
                     lambda x: visforce.PassivityController(K_p=x), lambda x: visforce.PassivityController(x),
                     lambda x: visforce.Wall(contact=x), visforce.TwoLinkArm.from_scenario):
            try:
                make(junk)
            except (TypeError, ValueError):
                pass
            except RuntimeError as e:
                assert "no array here" in str(e)
