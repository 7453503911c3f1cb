"""The fitting simulator against the independent reference, at the true parameters.

For every law the reference simulator knows (:mod:`nvhlib.identification.reference`:
gear lash, Coulomb friction, knee spring, cubic spring, stick-slip clutch, tyre
compliance, engine mount, Hooke joint, and none), a noise-free record of the
book's tip-in scenario (the clutch's on the clutch scenario, whose excitation is
the same tip-in times 1.3 with a clamp-force dip) is made by the reference,
started

* from rest: zero speed and zero initial engine torque (the excitation shifted
  so that its first sample is zero), and
* under load: cruise at the scenario's operating speed under a steady engine
  torque of 30 N m (lash closed on its drive flank, springs pre-deflected, the
  clutch damper wound up, the clutch stuck carrying its torque),

and the diagnosis's own path (:meth:`nvhlib.identification.problem.Problem.simulate`,
which reads the record's declared steady start and solves the steady state with
the nonlinear elements, :func:`nvhlib.nonlinear.steady.steady_state`) simulates
the same record at the true parameters.  Every output channel must agree within
NRMSE 0.5 % (the issue's tolerance).

Why 0.5 % is a meaningful bound, and not a loose one: both sides solve the same
equations with first-order-hold inputs and located events, the reference with
Radau at rtol 1e-8, the fitting path with its fixed-grid exact integrator at four
sub-steps per sample (what the diagnosis uses).  Measured on this machine: the
lash, friction, knee-spring, clutch, tyre and linear cases agree within NRMSE
1.4e-6 on every channel from either start (under load at the initial speed the
record declares; read off its first 0.1 s it cost 2e-6), the cubic spring within
2.3e-5 (its cubic term is iterated per window by the fixed-grid integrator).  A
convention error leaves far more: the lash record under load simulated about its
first sample (lash mid-gap, inputs as deviations) misses by 0.28 to 0.38 (the
issue measured 0.19 on another driveline).  The bound sits two orders of
magnitude above the agreement and two below the convention error.  The record
started out of steady state (at rest deflections under load, with a declared
settling window) agrees within 2.4e-3: its initial speed is estimated from the
record while the driveline already oscillates.

The engine mount and the Hooke joint agree within NRMSE 2e-7 and 4e-6.  Two
disagreements were found on the way, and the fitting side was the wrong one
both times.  (1) The mount effect kept the final drive's inertia at the gear
coordinate :math:`\\theta_g/i`, whereas it turns at :math:`\\dot\\theta_g/i +
(1 - 1/i)\\dot\\theta_h` in the rolling housing: 0.5 % on ``a_pt``, gone once
the effect adds that kinetic energy (the reference's energy balance, checked by
hand in ``tests/test_reference.py``, misses by 1 % without it).  (2) The fitting
path read the initial speed off the record's first 0.1 s with a straight line,
which the joint's 8 Hz response biases by 0.2 rad/s (0.6 %); it now takes the
initial speed a record declares (the reference declares it).

Where the two laws differ in form, the reference is compared with the fitting
model that has the *same* law: the reference's cubic spring
(:class:`~nvhlib.identification.reference.CubicSpring`,
:math:`k_3\\delta^3`) against the engine's
:class:`~nvhlib.nonlinear.springs.PolynomialSpring` ``{3: k_3}`` at the same site
(the diagnosis's ``nonlinear_stiffness`` candidate is a knee spring; it is
compared with the reference's knee spring).  The stick-slip clutch is the one law
that is not identical in the two: while slipping the reference integrates the
slip of its series spring-damper (:math:`\\dot s = \\dot\\delta + (k(\\delta - s)
\\mp \\kappa F)/c`), the engine's clutch neglects the series spring's dynamics
and sticks where :math:`\\dot\\delta = 0`; the time constant :math:`c/k` is
short against the slip, and the case is held to the same bound.
"""

import dataclasses
from functools import cache

import numpy as np
import pytest

from nvhlib.identification.problem import build_problem
from nvhlib.identification.reference import (
    CoulombFriction,
    CubicSpring,
    EngineMount,
    GearLash,
    HookeJoint,
    KneeSpring,
    StickSlipClutch,
    TyreCompliance,
    scenario_record,
)
from nvhlib.identification.scenarios import get_scenario
from nvhlib.nonlinear.springs import PolynomialSpring

#: The issue's tolerance on every output channel [1].
TOLERANCE = 5e-3
DURATION = 4.0  # [s], as the diagnosis tests
LOAD = 30.0  # steady engine torque of the start under load [N m]
#: the housing of the mount case: 60 x the engine's inertia, as the effect fixes it
MOUNT = {"J_housing": 15.0}
K3 = 2e4  # cubic hardening of the clutch damper [N m/rad^3]: 1.3 times k_c at 0.16 rad

#: effect -> (scenario, reference laws, fitting effects, true effect parameters)
CASES = {
    "gear_lash": (
        "tipin_shuffle",
        [GearLash("driveshaft", gap=0.05)],
        [("gear_lash", "driveshaft")],
        {"b_driveshaft": 0.05},
    ),
    "coulomb_friction": (
        "tipin_shuffle",
        [CoulombFriction("clutch_damper", level=15.0)],
        [("coulomb_friction", "clutch_damper")],
        {"Tf_clutch_damper": 15.0},
    ),
    "knee_spring": (
        "tipin_shuffle",
        [KneeSpring("clutch_damper", knee=0.05, ratio=2.0)],
        [("nonlinear_stiffness", "clutch_damper")],
        {"knee_clutch_damper": 0.05, "alpha_clutch_damper": 2.0},
    ),
    "cubic_spring": (
        "tipin_shuffle",
        [CubicSpring("clutch_damper", coefficient=K3)],
        "cubic",  # the fitting model with the same law: a PolynomialSpring {3: k3}
        {},
    ),
    "stick_slip_clutch": (
        "clutch_stickslip",
        [StickSlipClutch("clutch", capacity=0.05, static_ratio=1.3, signal="F_c")],
        [("clutch_stick_slip", "clutch")],
        {"kappa_clutch": 0.05, "rs_clutch": 1.3},
    ),
    "tyre_compliance": (
        "tipin_shuffle",
        [TyreCompliance("driveshaft", inertia=3.0, stiffness=8e4, damping=1500.0)],
        [("tire_compliance", "driveshaft")],
        {"J_wheel": 3.0, "k_tire": 8e4, "c_tire": 1500.0},
    ),
    "engine_mount": (
        "tipin_shuffle",
        [EngineMount("T_e", inertia=MOUNT["J_housing"], stiffness=6e4, damping=150.0)],
        [("engine_mount_compliance", "T_e")],
        {**MOUNT, "k_mount": 6e4, "c_mount": 150.0},
    ),
    "hooke_joint": (
        "tipin_shuffle",
        [HookeJoint("driveshaft", angle=0.1, phase=1.0)],
        [("hooke_joint", "driveshaft")],
        {"beta_driveshaft": 0.1, "phase_driveshaft": 1.0},
    ),
    "none": ("tipin_shuffle", [], [], {}),
}
STARTS = {
    "from_rest": {"initial_load": {"T_e": 0.0}, "speed": 0.0},
    "under_load": {"initial_load": {"T_e": LOAD}},
}


def nrmse(simulated, measured):
    """||y_sim - y_ref|| / ||y_ref - mean(y_ref)|| [1]."""
    spread = np.linalg.norm(measured - measured.mean())
    return float(np.linalg.norm(simulated - measured) / spread)


def fitting_problem(effect, record):
    """The diagnosis's problem of the record at the true parameters."""
    name, _laws, effects, truth = CASES[effect]
    sc = get_scenario(name)
    if effects == "cubic":
        problem = build_problem(sc, record)
        model = problem.model.copy(f"{problem.model.name}__cubic")
        model.add_element(PolynomialSpring("cubic_clutch_damper", "engine", "gearbox", {3: K3}))
        return dataclasses.replace(problem, model=model)
    return build_problem(sc, record, effects, parameters=truth)


@cache
def reference_record(effect, start):
    """The reference's noise-free record of one case (made once per test process)."""
    name, laws, _effects, _truth = CASES[effect]
    return scenario_record(name, laws, duration=DURATION, noise=0.0, seed=3, **STARTS[start])


def agreement(effect, start):
    record = reference_record(effect, start)
    problem = fitting_problem(effect, record)
    assert problem.start == "steady"  # the reference's record declares its steady start
    sim = problem.simulate()
    out = {}
    for channel, measured in record.outputs.items():
        if not np.any(measured):  # a sensor on a body the model holds still
            assert not np.any(sim.output(channel)), channel
            continue
        out[channel] = nrmse(sim.output(channel), measured)
    return record, out


@pytest.mark.parametrize("start", sorted(STARTS))
@pytest.mark.parametrize("effect", sorted(CASES))
def test_fitting_simulator_agrees_with_the_reference(effect, start):
    _record, errors = agreement(effect, start)
    print(f"NRMSE {effect} {start}: " + ", ".join(f"{k} {v:.2e}" for k, v in errors.items()))
    assert errors
    bad = {k: v for k, v in errors.items() if not v < TOLERANCE}
    assert not bad, f"{effect} {start}: NRMSE above {TOLERANCE:g}: {bad}"


def test_under_load_the_lash_starts_closed_on_its_drive_flank():
    record, _ = agreement("gear_lash", "under_load")
    assert record.metadata["synthetic"]["operating_point"]["modes"] == ["contact+"]
    problem = fitting_problem("gear_lash", record)
    sim = problem.simulate()
    twist = sim.twists["driveshaft"][0][0]
    assert twist > 0.05 / 2  # beyond half the gap: in contact on the drive flank


def test_the_first_sample_convention_is_wrong_under_load():
    """The control: the same record simulated about its first sample (lash mid-gap,
    inputs as deviations) misses the reference by far more than the tolerance."""
    name, _laws, effects, truth = CASES["gear_lash"]
    record = reference_record("gear_lash", "under_load")
    sc = get_scenario(name)
    problem = build_problem(sc, record, effects, parameters=truth, start="first_sample")
    sim = problem.simulate()
    worst = max(nrmse(sim.output(ch), record.outputs[ch]) for ch in ("n_e", "n_w", "a_x"))
    assert worst > 10 * TOLERANCE


#: At rest and unloaded the Hooke joint's twist e(theta_1) still offsets the shaft's ends (the
#: steady start balances it; a start about the first sample leaves the shaft twisted by -e).
RELAXED_AT_REST = sorted(set(CASES) - {"hooke_joint"})


@pytest.mark.parametrize("effect", RELAXED_AT_REST)
def test_a_record_from_rest_and_unloaded_is_simulated_as_before(effect):
    """First inputs zero, at rest: the steady start is today's start (deviations about the
    first sample, elements relaxed), to round-off, so earlier answers do not change."""
    record = reference_record(effect, "from_rest")
    steady = fitting_problem(effect, record)
    before = dataclasses.replace(steady, start="first_sample")
    a, b = steady.simulate(), before.simulate()
    for channel in record.outputs:
        y = b.output(channel)
        assert np.max(np.abs(a.output(channel) - y)) <= 1e-12 * max(np.max(np.abs(y)), 1.0)


def test_a_record_started_at_rest_with_a_settling_window_agrees_too():
    """Declared out of steady state (zero deflections at cruise speed under 30 N m, settling
    window 0.5 s): the fitting path starts where the reference did and leaves the settling
    window out of the fit."""
    name, laws, effects, truth = CASES["gear_lash"]
    record = scenario_record(
        name,
        laws,
        duration=DURATION,
        noise=0.0,
        seed=3,
        initial_load={"T_e": LOAD},
        start="rest",
        settling=0.5,
    )
    problem = build_problem(get_scenario(name), record, effects, parameters=truth)
    assert problem.start == "rest"
    assert problem.train.start == int(0.5 * record.sample_rate)
    sim = problem.simulate()
    for channel in ("n_e", "n_w", "a_x"):
        assert nrmse(sim.output(channel), record.outputs[channel]) < TOLERANCE, channel
