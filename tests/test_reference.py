"""The independent reference simulator: analytic known answers and independent checks.

Known answers are solved by hand from the free-body diagrams (no nvhlib code);
the independent checks compare two integrators, two tolerances and, for linear
truths, scipy's matrix-exponential ``lsim``.
"""

import math

import numpy as np
import pytest
from scipy.signal import StateSpace, lsim

from nvhlib.core.model import Model
from nvhlib.identification.measurement import load_measurement, save_measurement
from nvhlib.identification.reference import (
    CoulombFriction,
    CubicSpring,
    EngineMount,
    GearLash,
    HookeJoint,
    KneeSpring,
    ReferenceError,
    StickSlipClutch,
    TyreCompliance,
    scenario_record,
    simulate_reference,
    truth_model,
)
from nvhlib.identification.scenarios import clutch_model, get_scenario, tipin_model
from nvhlib.linear.system import LinearSystem

TIPIN = get_scenario("tipin_shuffle").values
CLUTCH = get_scenario("clutch_stickslip").values
W_E = 2000.0 * math.pi / 30.0  # engine speed of the tip-in scenario [rad/s]


def nrmse(a, b):
    return float(np.linalg.norm(a - b) / max(np.linalg.norm(b - b.mean()), 1e-300))


def tipin_rigid(T_e, values=TIPIN, w_e=W_E):
    """Hand solution of the tip-in driveline turning as a rigid body at w_e under T_e.

    Referred to the wheels: J = J_v + J_f + i^2 (J_g + J_e); the vehicle accelerates at
    alpha = (i T_e - c_v w_v) / J with w_v = w_e / i; the drive shaft carries what the
    vehicle needs, T_d = J_v alpha + c_v w_v; the clutch damper T_c = T_e - J_e i alpha.
    """
    v = values
    i = v["i"]
    w_v = w_e / i
    J = v["J_v"] + v["J_f"] + i**2 * (v["J_g"] + v["J_e"])
    alpha = (i * T_e - v["c_v"] * w_v) / J
    return {
        "alpha_v": alpha,
        "T_d": v["J_v"] * alpha + v["c_v"] * w_v,
        "T_c": T_e - v["J_e"] * i * alpha,
        "w_v": w_v,
    }


def tipin_deflections(q, values=TIPIN):
    """Clutch-damper and drive-shaft twists from DOFs (engine, gearbox, vehicle)."""
    return q[0] - q[1], q[1] / values["i"] - q[2]


def run_tipin(hidden, T_e, duration=0.5, **options):
    t = np.arange(int(duration * 200)) / 200.0
    T = np.full(t.size, T_e) if np.isscalar(T_e) else T_e
    speeds = options.pop("speeds", {"engine": W_E})
    return simulate_reference(
        tipin_model(),
        TIPIN,
        hidden,
        t,
        {"T_e": T},
        outputs=["velocity:engine", "velocity:vehicle", "acceleration:vehicle", "force:driveshaft"],
        speeds=speeds,
        **options,
    )


# -- analytic known answers ---------------------------------------------------------------


def test_disc_stops_under_coulomb_friction_at_the_analytic_time():
    """J w' = -c w - T_f: w = (w0 + T_f/c) exp(-c t/J) - T_f/c, stop at (J/c) ln(1 + c w0/T_f)."""
    J, c, Tf, w0 = 0.5, 0.2, 2.0, 10.0
    m = Model("disc")
    Js, cs = m.parameters("J c")
    m.add_body("disc", theta=Js)
    m.add_damper("bearing", "disc", None, c=cs)
    t = np.linspace(0.0, 4.0, 801)
    sim = simulate_reference(
        m,
        {"J": J, "c": c},
        [CoulombFriction(("disc", None), level=Tf)],
        t,
        {},
        outputs=["velocity:disc"],
        speeds={"disc": w0},
    )
    t_stop = J / c * math.log(1 + c * w0 / Tf)
    assert len(sim.events) == 1
    te, _law, old, new = sim.events[0]
    assert (old, new) == ("slip+", "stuck")
    assert te == pytest.approx(t_stop, rel=1e-9)
    w = sim.outputs["velocity:disc"]
    moving = t < t_stop
    exact = (w0 + Tf / c) * np.exp(-c * t[moving] / J) - Tf / c
    assert np.max(np.abs(w[moving] - exact)) < 1e-7 * w0
    assert np.all(w[~moving] == 0.0)  # true stick: at rest, exactly


def test_lash_free_steady_state_equals_the_linear_static_solution():
    """Grounded chain, constant force: the start is q = K^-1 B0 u, with a cubic spring at rest."""
    m = Model("chain")
    m1, m2, k1, k2, c1 = m.parameters("m1 m2 k1 k2 c1")
    m.add_body("a", x=m1)
    m.add_body("b", x=m2)
    m.add_connection("ground_spring", "a", None, k=k1, c=c1)
    m.add_spring("link", "a", "b", k=k2)
    m.add_force("F", on="b")
    vals = {"m1": 2.0, "m2": 1.0, "k1": 3000.0, "k2": 1000.0, "c1": 5.0}
    t = np.linspace(0.0, 0.2, 41)
    sim = simulate_reference(m, vals, [], t, {"F": np.full(t.size, 50.0)}, outputs=["a", "b"])
    lin = LinearSystem(m, vals)
    expected = np.linalg.solve(lin.K, lin.B0 @ [50.0])
    assert np.allclose(sim.start.q, expected, rtol=1e-12)
    # and the analytic values: x_a = F/k1, x_b = F/k1 + F/k2
    assert sim.start.q == pytest.approx([50.0 / 3000.0, 50.0 / 3000.0 + 50.0 / 1000.0], rel=1e-12)
    assert np.max(np.abs(sim.outputs["b"] - expected[1])) < 1e-12  # it stays there


def test_driveline_without_lash_starts_at_its_rigid_body_steady_state():
    sim = run_tipin([], T_e=40.0, duration=0.1)
    hand = tipin_rigid(40.0)
    c_twist, d_twist = tipin_deflections(sim.start.q)
    assert TIPIN["k_c"] * c_twist == pytest.approx(hand["T_c"], rel=1e-10)
    assert TIPIN["k_d"] * d_twist == pytest.approx(hand["T_d"], rel=1e-10)
    assert sim.start.v == pytest.approx([W_E, W_E, hand["w_v"]], rel=1e-12)
    assert sim.outputs["acceleration:vehicle"][0] == pytest.approx(hand["alpha_v"], rel=1e-8)


@pytest.mark.parametrize("T_e", [10.0, 60.0, -20.0])
def test_lash_closes_on_the_loaded_flank_with_deflection_gap_over_two_plus_t_over_k(T_e):
    gap = 3.0 * math.pi / 180  # 3 deg of half-shaft lash
    sim = run_tipin([GearLash("driveshaft", gap=gap)], T_e=T_e, duration=0.1)
    hand = tipin_rigid(T_e)
    _c, twist = tipin_deflections(sim.start.q)
    flank = math.copysign(1.0, hand["T_d"])
    assert twist == pytest.approx(flank * gap / 2 + hand["T_d"] / TIPIN["k_d"], rel=1e-10)
    assert sim.start.modes == ("contact+" if flank > 0 else "contact-",)
    assert sim.start.residual < 1e-12


def test_cubic_spring_static_deflection_is_the_root_of_the_cubic():
    """k x + k3 x^3 = F has one real root; the start is there."""
    k, k3, F = 2000.0, 4e7, 300.0
    m = Model("mass")
    ms, ks = m.parameters("m k")
    m.add_body("mass", x=ms)
    m.add_spring("spring", "mass", None, k=ks)
    m.add_force("F", on="mass")
    t = np.linspace(0.0, 0.1, 21)
    sim = simulate_reference(
        m,
        {"m": 1.0, "k": k},
        [CubicSpring("spring", coefficient=k3)],
        t,
        {"F": np.full(t.size, F)},
        outputs=["mass"],
    )
    roots = np.roots([k3, 0.0, k, -F])
    x = float(roots[np.argmin(np.abs(roots.imag))].real)
    assert sim.start.q[0] == pytest.approx(x, rel=1e-12)
    assert x < F / k  # hardening
    assert np.max(np.abs(sim.outputs["mass"] - x)) < 1e-12


def test_knee_spring_static_deflection_beyond_the_knee():
    k, knee, ratio, F = 2000.0, 0.01, 3.0, 50.0
    m = Model("mass")
    ms, ks = m.parameters("m k")
    m.add_body("mass", x=ms)
    m.add_spring("spring", "mass", None, k=ks)
    m.add_force("F", on="mass")
    t = np.linspace(0.0, 0.1, 21)
    sim = simulate_reference(
        m,
        {"m": 1.0, "k": k},
        [KneeSpring("spring", knee, ratio)],
        t,
        {"F": np.full(t.size, F)},
        outputs=["mass"],
    )
    assert sim.start.q[0] == pytest.approx(knee + (F - k * knee) / (k * (1 + ratio)), rel=1e-12)
    assert sim.start.modes == ("above",)


def test_clutch_starts_stuck_carrying_the_clutch_torque():
    """Locked clutch at the operating point: it carries T_e minus what the engine needs."""
    t = np.arange(40) / 200.0
    v = CLUTCH
    i, w_e, T_e = v["i"], 1500.0 * math.pi / 30.0, 30.0
    law = StickSlipClutch("clutch", capacity=0.05, static_ratio=1.3, signal="F_c")
    sim = simulate_reference(
        clutch_model(),
        v,
        [law],
        t,
        {"T_e": np.full(t.size, T_e)},
        signals={"F_c": np.full(t.size, 4000.0)},
        speeds={"engine": w_e},
    )
    J = v["J_v"] + v["J_f"] + i**2 * (v["J_g"] + v["J_e"])
    alpha_v = (i * T_e - v["c_v"] * w_e / i) / J
    assert sim.start.modes == ("stuck",)
    assert sim.start.forces["StickSlipClutch at 'clutch'"] == pytest.approx(
        T_e - v["J_e"] * i * alpha_v, rel=1e-10
    )


# -- starting under load ---------------------------------------------------------------------


def test_a_steady_start_stays_steady_and_a_rest_start_does_not():
    """Balanced load (i T_e = c_v w_v): started in steady state nothing moves but the rotation."""
    T_e = TIPIN["c_v"] * W_E / TIPIN["i"] / TIPIN["i"]
    lash = [GearLash("driveshaft", gap=0.05)]
    steady = run_tipin(lash, T_e=T_e, duration=1.0)
    assert np.max(np.abs(steady.outputs["velocity:engine"] - W_E)) < 1e-9 * W_E
    assert np.max(np.abs(steady.outputs["acceleration:vehicle"])) < 1e-9
    assert steady.events == []
    rest = run_tipin(lash, T_e=T_e, duration=1.0, start="rest", settling=1.0)
    assert np.max(np.abs(rest.outputs["velocity:engine"] - W_E)) > 1e-2
    assert rest.solver["settling_window_s"] == 1.0


def test_a_rest_start_needs_a_declared_settling_window():
    with pytest.raises(ReferenceError, match="settling window"):
        run_tipin([], T_e=10.0, start="rest")


# -- independent checks ---------------------------------------------------------------------


def tipin_excitation(duration=2.0):
    t = np.arange(int(duration * 200)) / 200.0
    T = 10.0 + 110.0 * np.clip((t - 0.3) / 0.08, 0, 1) - 160.0 * np.clip((t - 1.1) / 0.08, 0, 1)
    return T


@pytest.mark.parametrize(
    "hidden",
    [
        [GearLash("driveshaft", gap=0.05)],
        [GearLash("driveshaft", gap=0.05, clip=False)],
        [CoulombFriction("clutch_damper", level=15.0)],
        [CoulombFriction("clutch_damper", level=15.0, law="tanh", v_scale=0.05)],
        [KneeSpring("clutch_damper", knee=0.05, ratio=2.0)],
        [CubicSpring("clutch_damper", coefficient=2e5)],
    ],
    ids=["lash", "lash-pulling", "coulomb-stick", "coulomb-tanh", "knee", "cubic"],
)
def test_two_integrators_agree_for_every_law(hidden):
    """Radau with the analytic Jacobian against the explicit DOP853, both with located events:
    every output within NRMSE 1e-5 (the tolerance of each run is rtol 1e-8)."""
    T = tipin_excitation(1.5)
    radau = run_tipin(hidden, T_e=T, duration=1.5)
    dop = run_tipin(hidden, T_e=T, duration=1.5, method="DOP853")
    for spec, y in radau.outputs.items():
        assert nrmse(dop.outputs[spec], y) < 1e-5, spec
    assert [e[2:] for e in dop.events] == [e[2:] for e in radau.events]


def test_halving_and_more_the_tolerance_changes_nothing():
    T = tipin_excitation(1.5)
    hidden = [GearLash("driveshaft", gap=0.05)]
    coarse = run_tipin(hidden, T_e=T, duration=1.5, rtol=1e-7)
    fine = run_tipin(hidden, T_e=T, duration=1.5, rtol=1e-10)
    assert len(fine.events) >= 4  # the lash is crossed
    for spec, y in fine.outputs.items():
        assert nrmse(coarse.outputs[spec], y) < 1e-5, spec


@pytest.mark.parametrize("tyre", [False, True])
def test_linear_truth_equals_the_matrix_exponential_solution(tyre):
    """No nonlinear law: the reference equals scipy's lsim (first-order hold) of LinearSystem's
    state space from the same steady start, NRMSE < 1e-6."""
    hidden = (
        [TyreCompliance("driveshaft", inertia=3.0, stiffness=8e4, damping=1500.0)] if tyre else []
    )
    T = tipin_excitation(1.5)
    sim = run_tipin(hidden, T_e=T, duration=1.5)
    model, vals = truth_model(tipin_model(), TIPIN, hidden)
    lin = LinearSystem(model, vals)
    outs = ["velocity:engine", "velocity:vehicle", "acceleration:vehicle"]
    ss = lin.state_space(outs)
    x0 = np.concatenate([sim.start.q, sim.start.v])  # B1 = 0: z = q'
    _t, y, _x = lsim(StateSpace(ss.A, ss.B, ss.C, ss.D), T, sim.time, X0=x0, interp=True)
    for k, spec in enumerate(outs):
        assert nrmse(sim.outputs[spec], y[:, k]) < 1e-6, spec


def test_clutch_that_never_slips_equals_the_locked_linear_clutch():
    t = np.arange(300) / 200.0
    T = 1.3 * tipin_excitation(1.5)
    F = np.full(t.size, 4000.0)
    w_e = 1500.0 * math.pi / 30.0
    strong = StickSlipClutch("clutch", capacity=10.0, static_ratio=1.2, signal="F_c")
    sim = simulate_reference(
        clutch_model(),
        CLUTCH,
        [strong],
        t,
        {"T_e": T},
        signals={"F_c": F},
        outputs=["velocity:engine", "velocity:gearbox"],
        speeds={"engine": w_e},
    )
    assert sim.events == []
    lin = LinearSystem(clutch_model(), CLUTCH)
    ss = lin.state_space(["velocity:engine", "velocity:gearbox"])
    x0 = np.concatenate([sim.start.q, sim.start.v])
    _t, y, _x = lsim(StateSpace(ss.A, ss.B, ss.C, ss.D), T, t, X0=x0, interp=True)
    assert nrmse(sim.outputs["velocity:engine"], y[:, 0]) < 1e-6
    assert nrmse(sim.outputs["velocity:gearbox"], y[:, 1]) < 1e-6


def test_clutch_slips_when_the_clamp_force_dips():
    """A clamp-force dip below the torque it must carry: it slips and sticks again."""
    t = np.arange(300) / 200.0
    T = np.full(t.size, 60.0)
    F = 4000.0 - 3500.0 * np.exp(-0.5 * ((t - 0.7) / 0.1) ** 2)
    law = StickSlipClutch("clutch", capacity=0.05, static_ratio=1.3, signal="F_c")
    sim = simulate_reference(
        clutch_model(),
        CLUTCH,
        [law],
        t,
        {"T_e": T},
        signals={"F_c": F},
        outputs=["velocity:engine", "velocity:gearbox"],
        speeds={"engine": 1500.0 * math.pi / 30.0},
    )
    kinds = [(e[2], e[3]) for e in sim.events]
    assert kinds[0] == ("stuck", "slip+") and ("slip+", "stuck") in kinds
    slip = sim.outputs["velocity:engine"] - sim.outputs["velocity:gearbox"]
    assert np.max(slip) > 0.1  # the engine runs ahead while it slips [rad/s]


# -- the book's scenarios --------------------------------------------------------------------


def test_scenario_record_is_labelled_synthetic_and_round_trips(tmp_path):
    rec = scenario_record(
        "tipin_shuffle",
        [GearLash("driveshaft", gap=0.05)],
        initial_load={"T_e": 10.0},
        duration=1.0,
        seed=4,
    )
    how = rec.metadata["synthetic"]
    assert how["generator"] == "nvhlib.identification.reference.scenario_record"
    assert how["truth"]["hidden"] == [
        {
            "law": "GearLash",
            "site": "driveshaft",
            "gap": 0.05,
            "stiffness": None,
            "damping": None,
            "clip": True,
        }
    ]
    assert how["operating_point"]["modes"] == ["contact+"]
    assert how["operating_point"]["initial_inputs"] == {"T_e": 10.0}
    assert "SYNTHETIC" in rec.metadata["description"]
    assert np.mean(rec.outputs["n_e"][:10]) == pytest.approx(W_E, rel=1e-3)  # absolute, cruise
    path, _ = save_measurement(tmp_path / "rec.csv", rec)
    back = load_measurement(path, expected=get_scenario("tipin_shuffle").expected())
    assert back.metadata["synthetic"]["truth"]["hidden"][0]["law"] == "GearLash"


@pytest.mark.parametrize(
    ("name", "hidden"),
    [
        ("clutch_stickslip", [StickSlipClutch("clutch", 0.05, 1.3, signal="F_c")]),
        ("quarter_car", [KneeSpring("suspension", knee=0.03, ratio=2.0)]),
        ("quarter_car", [CoulombFriction("suspension", level=100.0)]),
        ("tipin_shuffle", [TyreCompliance("driveshaft", 3.0, 8e4, 1500.0)]),
    ],
)
def test_scenario_record_runs_the_other_scenarios(name, hidden):
    rec = scenario_record(name, hidden, duration=1.0, noise=0.0)
    sc = get_scenario(name)
    assert set(rec.outputs) == set(sc.outputs) and set(rec.inputs) == set(sc.inputs)
    assert all(np.all(np.isfinite(y)) for y in rec.outputs.values())


def test_initial_load_shifts_the_input_to_the_given_level():
    rec = scenario_record("tipin_shuffle", [], initial_load={"T_e": 35.0}, duration=0.5, noise=0)
    assert rec.inputs["T_e"][0] == 35.0


# -- bad input --------------------------------------------------------------------------------


def test_bad_input_is_refused_with_a_clear_message():
    with pytest.raises(ReferenceError, match="not a connection"):
        run_tipin([GearLash("no_such_shaft", gap=0.05)], T_e=10.0)
    with pytest.raises(ReferenceError, match="gap must be a positive number"):
        run_tipin([GearLash("driveshaft", gap=-0.05)], T_e=10.0)
    with pytest.raises(ReferenceError, match="static capacity"):
        t = np.arange(20) / 200.0
        weak = StickSlipClutch("clutch", capacity=1e-4, static_ratio=1.0, signal="F_c")
        simulate_reference(
            clutch_model(),
            CLUTCH,
            [weak],
            t,
            {"T_e": np.full(t.size, 80.0)},
            signals={"F_c": np.full(t.size, 4000.0)},
            speeds={"engine": 150.0},
        )
    with pytest.raises(ReferenceError, match="not a rigid-body motion"):
        run_tipin([], T_e=10.0, speeds={"engine": W_E, "vehicle": W_E})
    with pytest.raises(ReferenceError, match="already replaced"):
        run_tipin([GearLash("driveshaft", 0.05), GearLash("driveshaft", 0.02)], T_e=10.0)
    with pytest.raises(ReferenceError, match="v_scale"):
        run_tipin([CoulombFriction("clutch_damper", 10.0, law="tanh")], T_e=10.0)
    with pytest.raises(ReferenceError, match="output 'velocity:nowhere'"):
        simulate_reference(
            tipin_model(),
            TIPIN,
            [],
            np.arange(10) / 200.0,
            {"T_e": np.full(10, 10.0)},
            outputs=["velocity:nowhere"],
        )
    with pytest.raises(ReferenceError, match="initial_load"):
        scenario_record("tipin_shuffle", [], initial_load={"T_x": 1.0}, duration=0.2)


def test_tyre_truth_has_a_wheel_that_the_wheel_speed_sensor_reads():
    tyre = TyreCompliance("driveshaft", inertia=3.0, stiffness=8e4, damping=1500.0)
    sim = run_tipin([tyre], T_e=tipin_excitation(1.0), duration=1.0)
    model, vals = truth_model(tipin_model(), TIPIN, [tyre])
    assert "wheel" in model.bodies and "tyre" in model.elements
    t = sim.time
    out = simulate_reference(
        tipin_model(),
        TIPIN,
        [tyre],
        t,
        {"T_e": tipin_excitation(1.0)},
        outputs=["velocity:wheel", "velocity:vehicle"],
        speeds={"engine": W_E},
    ).outputs
    assert out["velocity:wheel"][0] == pytest.approx(out["velocity:vehicle"][0], rel=1e-12)
    slip = out["velocity:wheel"] - out["velocity:vehicle"]
    assert np.max(np.abs(slip)) > 1e-4  # the tyre winds up during the tip-in [rad/s]


# -- how a record declares its start (nvhlib.identification.operating_point) ---------------


def test_records_declare_where_they_start_and_an_undeclared_drifting_one_is_refused():
    from nvhlib.identification.calibration import build_problem
    from nvhlib.identification.measurement import Measurement
    from nvhlib.identification.operating_point import declared_start
    from nvhlib.identification.synthetic import make_record

    sc = get_scenario("tipin_shuffle")
    ref = scenario_record(sc, [], initial_load={"T_e": 30.0}, duration=1.0, noise=0.0)
    assert declared_start(ref) == ("steady", 0.0)
    assert build_problem(sc, ref).start == "steady"
    rest = scenario_record(sc, [], duration=1.0, noise=0.0, start="rest", settling=0.25)
    assert declared_start(rest) == ("rest", 0.25)
    fit = make_record(sc, [], time=1.0, seed=1, engine="fitting")
    assert declared_start(fit) == ("first_sample", 0.0)
    assert build_problem(sc, fit).start == "first_sample"
    made = make_record(sc, [], time=1.0, seed=1, engine="reference")
    assert declared_start(made) == ("steady", 0.0)
    # undeclared: steady over its leading window -> steady; drifting -> refused in one line
    plain = Measurement(ref.time, dict(ref.inputs), dict(ref.outputs), ref.units, scenario=sc.name)
    assert build_problem(sc, plain).start == "steady"
    ramp = dict(ref.inputs)
    ramp["T_e"] = 30.0 + 400.0 * ref.time
    drifting = Measurement(ref.time, ramp, dict(ref.outputs), ref.units, scenario=sc.name)
    with pytest.raises(ValueError, match=r"input 'T_e' drifts .* declare its start") as err:
        build_problem(sc, drifting)
    assert "\n" not in str(err.value)
    with pytest.raises(ValueError, match="settling window"):
        build_problem(sc, drifting, start="rest")
    assert build_problem(sc, drifting, start="rest", settling=0.1).train.start == 20


def test_make_record_with_the_reference_refuses_an_effect_it_has_no_law_for(monkeypatch):
    import dataclasses

    from nvhlib.identification.effects import EFFECTS
    from nvhlib.identification.synthetic import make_record

    own = dataclasses.replace(EFFECTS["gear_lash"], name="users_lash")
    monkeypatch.setitem(EFFECTS, "users_lash", own)
    with pytest.raises(ValueError, match="no law for effect 'users_lash'"):
        make_record(
            get_scenario("tipin_shuffle"),
            [("users_lash", "driveshaft")],
            time=0.5,
            engine="reference",
        )


@pytest.mark.parametrize(
    "effect", [("engine_mount_compliance", "T_e"), ("hooke_joint", "driveshaft")]
)
def test_make_record_with_the_reference_writes_the_mount_and_the_hooke_joint(effect):
    """The diagnosis's effects map to the reference's laws with the effect's true values (the
    housing inertia too, which the effect fixes rather than frees)."""
    from nvhlib.identification.synthetic import make_record

    rec = make_record(get_scenario("tipin_shuffle"), [effect], time=0.5, seed=4, engine="reference")
    how = rec.metadata["synthetic"]
    (law,) = how["truth"]["hidden"]
    truth = how["truth"]["parameters"]
    if effect[0] == "hooke_joint":
        assert law["law"] == "HookeJoint" and law["site"] == "driveshaft"
        assert (law["angle"], law["phase"]) == (truth["beta_driveshaft"], truth["phase_driveshaft"])
    else:
        assert law["law"] == "EngineMount" and law["site"] == "T_e"
        assert (law["stiffness"], law["damping"]) == (truth["k_mount"], truth["c_mount"])
        assert "J_housing" not in truth and law["inertia"] > 0  # fixed, not calibrated
        assert np.std(rec.outputs["a_pt"]) > 0  # the housing moves and its sensor reads it


# -- the engine mount and the Hooke joint ----------------------------------------------


def mounted_gearbox(J_f=0.5):
    """engine --k_c-- gearbox =i= final --k_d-- ground, housing on mounts (wheels held)."""
    m = Model("mounted")
    Je, Jg, Jf, kc, cc, kd, cd, i = m.parameters("J_e J_g J_f k_c c_c k_d c_d i")
    m.add_body("engine", theta=Je)
    m.add_body("gearbox", theta=Jg)
    m.add_body("final", theta=Jf)
    m.add_shaft("clutch", "engine", "gearbox", k=kc, c=cc)
    m.add_gear_pair("gear", "gearbox", "final", ratio=i)
    m.add_shaft("output", "final", None, k=kd, c=cd)
    m.add_torque("T", on="engine")
    vals = {"J_e": 0.2, "J_g": 0.05, "J_f": J_f, "k_c": 800.0, "c_c": 1.0}
    vals.update({"k_d": 2e4, "c_d": 8.0, "i": 4.0})
    return m, vals


def cumulative(power, t):
    """Trapezoidal time integral from the first sample [J]."""
    return np.concatenate([[0.0], np.cumsum(np.diff(t) * 0.5 * (power[1:] + power[:-1]))])


MOUNT = EngineMount("T", inertia=3.0, stiffness=3e4, damping=40.0)


@pytest.mark.parametrize(("T", "ratio"), [(50.0, 4.0), (-20.0, 4.0), (30.0, 1.0)])
def test_housing_rolls_back_by_the_whole_output_torque_over_the_mount_stiffness(T, ratio):
    """Free body of the housing at rest, wheels held: the engine's reaction -T and the gear
    reaction -(i - 1) T, so theta_h = -i T / k_m (-T / k_m through a 1:1 gear); the output
    shaft twists by i T / k_d through the housing-relative gear, theta_g / i + (1 - 1/i)
    theta_h."""
    m, vals = mounted_gearbox()
    vals["i"] = ratio
    t = np.linspace(0.0, 0.2, 201)
    sim = simulate_reference(m, vals, [MOUNT], t, {"T": np.full(t.size, T)}, ["housing.theta"])
    i = vals["i"]
    dof = sim.dof_names
    q = sim.start.q
    th = q[dof.index("housing.theta")]
    assert th == pytest.approx(-i * T / MOUNT.stiffness, rel=1e-12)
    final = q[dof.index("gearbox.theta")] / i + (1 - 1 / i) * th
    assert final == pytest.approx(i * T / vals["k_d"], rel=1e-12)
    clutch = q[dof.index("engine.theta")] - q[dof.index("gearbox.theta")]
    assert clutch == pytest.approx(T / vals["k_c"], rel=1e-12)
    # steady under a steady torque: the roll does not move over the run
    roll = sim.outputs["housing.theta"]
    assert np.max(np.abs(roll - th)) < 1e-9 * abs(th)


def test_mounted_powertrain_keeps_its_energy_balance_with_the_final_drive_turning_in_the_housing():
    """The input torque acts between crank and housing, so its power is T (w_e - w_h); it goes
    into the kinetic energy (the final drive at its ABSOLUTE speed w_g / i + (1 - 1/i) w_h),
    the springs and the dampers.  Checked by hand from the states, to 1e-5 of the work (the
    trapezoidal rule's error at 10 kHz on the 20-30 Hz modes is about 1e-6)."""
    m, vals = mounted_gearbox(J_f=0.5)
    t = np.linspace(0.0, 0.3, 3001)
    T = 60.0 * np.clip(t / 0.05, 0.0, 1.0) * (1 + 0.5 * np.sin(40.0 * t))
    sim = simulate_reference(m, vals, [MOUNT], t, {"T": T}, start="rest", settling=0.1, rtol=1e-10)
    i, a = vals["i"], 1 - 1 / vals["i"]
    dof = sim.dof_names
    qe, qg, qh = (sim.q[:, dof.index(f"{b}.theta")] for b in ("engine", "gearbox", "housing"))
    we, wg, wh = (sim.v[:, dof.index(f"{b}.theta")] for b in ("engine", "gearbox", "housing"))
    wf = wg / i + a * wh  # the final drive's absolute speed
    kinetic = 0.5 * (vals["J_e"] * we**2 + vals["J_g"] * wg**2 + vals["J_f"] * wf**2)
    kinetic += 0.5 * MOUNT.inertia * wh**2
    twist_c, twist_d = qe - qg, qg / i + a * qh
    spring = 0.5 * (vals["k_c"] * twist_c**2 + vals["k_d"] * twist_d**2 + MOUNT.stiffness * qh**2)
    loss = vals["c_c"] * (we - wg) ** 2 + vals["c_d"] * wf**2 + MOUNT.damping * wh**2
    work, lost = cumulative(T * (we - wh), t), cumulative(loss, t)
    balance = work - (kinetic + spring - kinetic[0] - spring[0]) - lost
    print("energy balance", np.max(np.abs(balance)) / np.max(np.abs(work)))
    assert np.max(np.abs(balance)) < 1e-5 * np.max(np.abs(work))
    # the check sees the final drive's housing term: without it the balance is far off
    kinetic_wrong = kinetic - 0.5 * vals["J_f"] * (wf**2 - (wg / i) ** 2)
    wrong = work - (kinetic_wrong + spring - kinetic_wrong[0] - spring[0]) - lost
    print("without the housing term", np.max(np.abs(wrong)) / np.max(np.abs(work)))
    assert np.max(np.abs(wrong)) > 1e-3 * np.max(np.abs(work))


def test_hooke_joint_on_a_stiff_shaft_follows_the_analytic_forced_response_at_twice_the_speed():
    """A flywheel turning at W drives a disc J through a stiff shaft (k, c) with an angled
    joint: x = theta_b - theta_a obeys J x'' + c x' + k x = phi, phi = -(beta^2/4)(k sin(wt + p)
    + c w cos(wt + p)), w = 2 W.  After the start has decayed x is the forced response
    -(beta^2/4) Im[(k + icw)/(k - Jw^2 + icw) exp(i(wt + p))], within 1e-6 of its amplitude."""
    m = Model("cardan")
    Ja, Jb, k, c = m.parameters("J_a J_b k c")
    m.add_body("a", theta=Ja)
    m.add_body("b", theta=Jb)
    m.add_shaft("prop", "a", "b", k=k, c=c)
    vals = {"J_a": 1e9, "J_b": 1.0, "k": 1e4, "c": 60.0}  # omega_n 100 rad/s, zeta 0.3
    beta, phase, W = 0.12, 0.7, 20.0
    t = np.linspace(0.0, 1.0, 2001)
    sim = simulate_reference(
        m, vals, [HookeJoint("prop", angle=beta, phase=phase)], t, {}, speeds={"a": W}, rtol=1e-10
    )
    qa, qb = sim.q[:, 0], sim.q[:, 1]
    w = 2.0 * W
    H = (vals["k"] + 1j * vals["c"] * w) / (vals["k"] - vals["J_b"] * w**2 + 1j * vals["c"] * w)
    forced = -(beta**2 / 4) * np.imag(H * np.exp(1j * (w * (t - t[0]) + 2 * qa[0] + phase)))
    late = t >= 0.5  # the start's transient has decayed by exp(-15)
    amplitude = beta**2 / 4 * abs(H)
    assert np.max(np.abs((qb - qa)[late] - forced[late])) < 1e-6 * amplitude
    assert np.max(np.abs(sim.v[:, 0] - W)) < 1e-9 * W  # the flywheel keeps its speed


def test_the_mount_and_the_joint_refuse_sites_they_cannot_run():
    m, vals = mounted_gearbox()
    t = np.linspace(0.0, 0.1, 11)
    with pytest.raises(ReferenceError, match="torque input"):
        simulate_reference(m, vals, [EngineMount("clutch", 1.0, 1.0, 0.0)], t, {"T": np.zeros(11)})
    with pytest.raises(ReferenceError, match="must be a connection"):
        simulate_reference(m, vals, [HookeJoint(("engine", None), 0.1)], t, {"T": np.zeros(11)})
    with pytest.raises(ReferenceError, match="angle"):
        simulate_reference(m, vals, [HookeJoint("clutch", 0.0)], t, {"T": np.zeros(11)})
