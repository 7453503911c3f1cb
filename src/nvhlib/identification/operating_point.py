"""The operating point of a record: the steady rigid-body motion it was logged about.

A record logged at cruise starts with the whole driveline turning at the
operating speed.  The identification simulates deviations from that
motion; :func:`rigid_velocity` gives the rigid-body velocity of every
coordinate at a given speed of one DOF, and :func:`operating_velocity` the
one a problem needs (only elements that read absolute positions, a Hooke
joint, need it) when a record is simulated about its first sample.

How a record starts is a property of the record: :func:`declared_start`
reads it from the record's metadata (a record of the independent
reference starts in steady state, or at rest with a settling window; a
record of :func:`nvhlib.identification.synthetic.make_record` about its
first sample), and :func:`record_start` decides it for a record that
declares nothing: one whose first samples are steady starts in steady
state (solved with the nonlinear elements, absolute:
:func:`nvhlib.nonlinear.steady.steady_state`), one that is not is refused
with a message saying how to declare it.  :func:`initial_speeds` gives the
measured initial speed the steady state turns at.
"""

import numpy as np

from nvhlib.linear.system import LinearSystem
from nvhlib.nonlinear.element import NonlinearElement
from nvhlib.nonlinear.kinematics import element_lever

__all__ = [
    "operating_velocity",
    "rigid_velocity",
    "declared_start",
    "record_start",
    "initial_speeds",
    "STEADY_WINDOW_S",
]

#: Length of the leading window in which an undeclared record must be steady [s].
STEADY_WINDOW_S = 0.05

_FITTING = "nvhlib.identification.synthetic.make_record"
_REFERENCE = "nvhlib.identification.reference.scenario_record"


def operating_velocity(problem, parameters):
    """Velocity of every coordinate at a problem's operating point [rad/s or m/s].

    The rigid-body mode of the stiffness matrix, scaled so that the
    scenario's speed DOF turns at the measured initial speed.

    Parameters
    ----------
    problem : nvhlib.identification.problem.Problem
        The problem (scenario, model and record).
    parameters : dict of str to float
        A value for every model symbol [SI].

    Returns
    -------
    ndarray, shape (n,) or None
        ``None`` when no element of the model reads absolute positions (the
        simulation does not need it), zero when the scenario has no speed
        channel or the model no rigid-body mode.

    Examples
    --------
    >>> from nvhlib.identification.calibration import build_problem
    >>> from nvhlib.identification.synthetic import load_book_record
    >>> sc, rec = load_book_record("tipin_A")
    >>> operating_velocity(build_problem(sc, rec), sc.values) is None   # no Hooke joint
    True
    """
    sc = problem.scenario
    sensing = any(
        isinstance(e, NonlinearElement) and e.sensors() for e in problem.model.elements.values()
    )
    if sc.speed is None or not sensing:
        return None
    speed = problem.offsets()[sc.speed[0]]
    return rigid_velocity(problem.model, parameters, sc.speed[1], speed)


def rigid_velocity(model, parameters, dof, speed, lin=None):
    """Velocity of every coordinate in rigid-body rotation at a given speed [rad/s].

    Parameters
    ----------
    model : nvhlib.core.model.Model
        A model whose stiffness matrix may have one rigid-body mode.
    parameters : dict of str to float
        A value for every symbol [SI].
    dof : str
        Body (or ``body.dof``) whose speed is given.
    speed : float
        Its speed [rad/s].
    lin : nvhlib.linear.system.LinearSystem, optional
        ``model`` evaluated at ``values``, if the caller has it already.

    Returns
    -------
    ndarray, shape (n,)
        Zero when the model has no rigid-body mode or the mode leaves ``dof``
        still.  Nonlinear elements with a stiffness ``k`` (lash, springs,
        stick-slip clutch, Hooke joint's shaft) count as rigid links.

    Examples
    --------
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> sc = get_scenario("tipin_shuffle")
    >>> v = rigid_velocity(sc.model(), sc.values, "engine", 100.0)
    >>> [round(float(x), 3) for x in v]  # independent coordinates: engine, gearbox, vehicle
    [100.0, 100.0, 12.5]
    """
    lin = LinearSystem(model, parameters) if lin is None else lin
    K = np.array(lin.K, dtype=float)
    scale = max(float(np.abs(np.diag(K)).max()), 1.0)
    for e in model.elements.values():
        if isinstance(e, NonlinearElement) and getattr(e, "k", None) is not None:
            G = element_lever(model, e, lin.parameters, lin.n)
            K = K + scale * np.outer(G, G)
    _u, s, vt = np.linalg.svd(K)
    mode = vt[-1]
    if s[-1] > 1e-9 * max(s[0], 1.0):
        return np.zeros(lin.n)
    name = dof if "." in dof else [d for d in lin.dof_names if d.startswith(dof + ".")][0]
    j = lin.dof_names.index(name)
    if abs(mode[j]) < 1e-12:
        return np.zeros(lin.n)
    return mode / mode[j] * speed


def declared_start(measurement):
    """How a record declares that it starts: ``(start, settling window)``.

    Parameters
    ----------
    measurement : nvhlib.identification.measurement.Measurement
        The record; its ``metadata["start"]`` (``"steady"``, ``"rest"`` or
        ``"first_sample"``, or a dict with ``"start"`` and
        ``"settling_window_s"``), else what its ``metadata["synthetic"]``
        says of how it was made.

    Returns
    -------
    start : str or None
        ``"steady"``, ``"rest"``, ``"first_sample"``, or None if undeclared.
    settling : float
        Declared settling window [s] (0 if none).

    Raises
    ------
    ValueError
        For a declaration that is not one of the starts, or a ``"rest"``
        start without a positive settling window.

    Examples
    --------
    >>> from nvhlib.identification.synthetic import load_book_record
    >>> declared_start(load_book_record("tipin_A")[1])   # made in steady state under load
    ('steady', 0.0)
    """
    meta = measurement.metadata or {}
    how = meta.get("synthetic") if isinstance(meta.get("synthetic"), dict) else {}
    decl = meta.get("start", how.get("start"))
    if decl is None and how.get("generator") == _REFERENCE:
        decl = {
            "start": how.get("operating_point", {}).get("start", "steady"),
            "settling_window_s": how.get("settling_window_s", 0.0),
        }
    elif decl is None and how.get("generator") == _FITTING:
        decl = "first_sample"
    if decl is None:
        return None, 0.0
    start, settling = (
        (decl, 0.0)
        if isinstance(decl, str)
        else (decl.get("start"), float(decl.get("settling_window_s") or 0.0))
    )
    label = measurement.source or measurement.scenario
    if start not in ("steady", "rest", "first_sample"):
        raise ValueError(
            f"record {label!r}: start {start!r} must be 'steady', 'rest' or 'first_sample'"
        )
    if start == "rest" and not settling > 0:
        raise ValueError(
            f"record {label!r}: a start at rest needs a settling window "
            "(metadata start: {'start': 'rest', 'settling_window_s': <seconds>})"
        )
    return start, settling


def record_start(scenario, measurement, model_inputs):
    """Decide how a record starts: its declaration, else steady if its first samples are.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
        Input channels and the speed channel.
    measurement : nvhlib.identification.measurement.Measurement
        The record.
    model_inputs : sequence of str
        The model inputs (element signals such as a clamp force are inputs too).

    Returns
    -------
    start : str
        ``"steady"``, ``"rest"`` or ``"first_sample"``.
    settling : float
        Settling window [s].

    Raises
    ------
    ValueError
        For an undeclared record whose inputs drift within its first
        :data:`STEADY_WINDOW_S` seconds (the means of the window's two halves
        differ by more than 2 % of the input's range), saying how to declare
        its start.

    Examples
    --------
    >>> from nvhlib.identification.reference import scenario_record
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> rec = scenario_record("tipin_shuffle", [], initial_load={"T_e": 30.0}, duration=0.5)
    >>> record_start(get_scenario("tipin_shuffle"), rec, ["T_e"])
    ('steady', 0.0)
    """
    start, settling = declared_start(measurement)
    if start is not None:
        return start, settling
    time = np.asarray(measurement.time, float)
    lead = np.flatnonzero(time <= time[0] + STEADY_WINDOW_S)
    lead = np.arange(max(lead.size, 4)) if time.size >= 4 else lead
    half = lead.size // 2
    for channel, (name, _unit) in scenario.inputs.items():
        x = np.asarray(measurement.inputs[channel], float)
        # a trend over the leading window (noise averages out): not in steady state
        drift = abs(np.mean(x[lead[half:]]) - np.mean(x[lead[:half]]))
        if name in model_inputs and drift > 0.02 * float(np.ptp(x)):
            raise ValueError(
                f"record {measurement.source or measurement.scenario!r}: input {channel!r} "
                f"drifts within its first {STEADY_WINDOW_S:g} s, so it does not start in "
                "steady state; declare its start (build_problem(..., start='rest', "
                "settling=<seconds>), or metadata start 'first_sample')"
            )
    return "steady", 0.0


def initial_speeds(problem):
    """Measured speed of the scenario's speed DOF at the record's start [rad/s or m/s].

    The speed the record declares for the DOF, if it does
    (``metadata["start"]["speeds"]``, or the operating point of a record of
    the independent reference); else the speed channel over its first 0.1 s
    (at most a tenth of the record), fitted with a straight line and read at
    the first sample (a record under load starts with the rigid-body
    acceleration of its initial load); for a record that does not start in
    steady state (``start="rest"``), a parabola over its first
    :data:`STEADY_WINDOW_S` seconds.  A response whose period is near the
    window biases the fit (a Hooke joint's twice-per-revolution forcing at
    8 Hz moves it by 0.1 % of the speed): a record that knows its initial
    speed should declare it.

    Parameters
    ----------
    problem : nvhlib.identification.problem.Problem
        The problem.

    Returns
    -------
    dict of str to float
        ``{dof: speed}``; empty when the scenario has no speed channel (the
        record starts at rest).

    Examples
    --------
    >>> from nvhlib.identification.calibration import build_problem
    >>> from nvhlib.identification.reference import scenario_record
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> rec = scenario_record("tipin_shuffle", [], duration=3.0, noise=0.0)
    >>> p = build_problem(get_scenario("tipin_shuffle"), rec)
    >>> {k: round(v, 6) for k, v in initial_speeds(p).items()}   # declared: 2000 rpm
    {'engine': 209.43951}
    """
    sc = problem.scenario
    if sc.speed is None:
        return {}
    channel, dof = sc.speed
    m = problem.measurement
    declared = _declared_speeds(m)
    if dof in declared:
        return {dof: declared[dof]}
    if problem.start == "steady":
        n0, degree = max(2, min(len(m.time) // 10, int(0.1 * sc.sample_rate))), 1
    else:  # not in steady state: the driveline oscillates from the start
        n0, degree = max(3, int(round(STEADY_WINDOW_S * sc.sample_rate)) + 1), 2
    t = np.asarray(m.time[:n0], float) - m.time[0]
    y = np.asarray(m.outputs[channel][:n0], float) / sc.outputs[channel][1]
    return {dof: float(np.polyfit(t, y, degree)[-1])}


def _declared_speeds(measurement):
    """Initial DOF speeds a record declares [rad/s or m/s] (empty if none)."""
    meta = measurement.metadata or {}
    decl = meta.get("start")
    if isinstance(decl, dict) and isinstance(decl.get("speeds"), dict):
        speeds = decl["speeds"]
    else:
        how = meta.get("synthetic") if isinstance(meta.get("synthetic"), dict) else {}
        point = how.get("operating_point") if how.get("generator") == _REFERENCE else None
        speeds = point.get("speeds", {}) if isinstance(point, dict) else {}
    out = {}
    for dof, value in speeds.items():
        if not isinstance(value, (int, float)) or isinstance(value, bool) or value != value:
            label = measurement.source or measurement.scenario
            raise ValueError(
                f"record {label!r}: declared speed of {dof!r} is not a number: {value!r}"
            )
        out[str(dof)] = float(value)
    return out
