"""Synthetic measurement records with hidden effects (labelled synthetic).

:func:`make_record` simulates a scenario's model with some effects added
("hidden"), its free parameters perturbed from nominal, and white Gaussian
noise on every output, and returns a :class:`nvhlib.identification.measurement.Measurement`
whose ``synthetic`` metadata says exactly how it was made: the generating
function, the hidden effects and their parameter values, the perturbed
parameters, the noise level and the seed.  By default (``engine="reference"``)
the record is simulated by the independent reference simulator
(:func:`nvhlib.identification.reference.scenario_record`: its own laws and
integrator, absolute coordinates, started in steady state under the
record's initial load), which shares no code path with the fits, so that a
fit tested on the record can see its own convention errors.  With
``engine="fitting"`` the same truth is simulated by the fits' own path
(:func:`nvhlib.identification.simulation.simulate_record`, the nonlinear
simulator's fixed-grid exact integrator, with four times more sub-steps,
about its first sample: inputs as deviations, elements relaxed at the
start; the record declares this ``start``): kept for effects a user
registers and the reference has no law for, and for comparing the two.

:func:`write_book_records` regenerates ``data/measurements/``.
"""

import math
from pathlib import Path

import numpy as np

from nvhlib.core.parameters import data_dir
from nvhlib.identification.calibration import build_problem
from nvhlib.identification.effects import get_effect
from nvhlib.identification.measurement import Measurement, save_measurement
from nvhlib.identification.operating_point import rigid_velocity
from nvhlib.identification.problem import effect_parameters

__all__ = [
    "make_record",
    "true_values",
    "write_book_records",
    "load_book_record",
    "BOOK_RECORDS",
    "LAW_FORMS",
    "RECORDS_FOLDER",
]

#: Folder of the book's records.
RECORDS_FOLDER = data_dir() / "measurements"

#: The book's records: file stem -> (scenario, hidden effects, seed).
BOOK_RECORDS = {
    "tipin_A": ("tipin_shuffle", [("gear_lash", "driveshaft")], 11),
    "tipin_B": (
        "tipin_shuffle",
        [("engine_mount_compliance", "T_e"), ("gear_lash", "driveshaft")],
        12,
    ),
    "clutch_A": ("clutch_stickslip", [("clutch_stick_slip", "clutch")], 21),
    "ride_A": ("quarter_car", [("coulomb_friction", "suspension")], 31),
    "ride_B": ("quarter_car", [], 32),
}


def true_values(scenario, hidden, perturb, rng, effect_spread=0.25, measurement=None):
    """Draw the true parameters: free ones perturbed, hidden effects' around nominal.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
    hidden : sequence of tuple of str
        ``(effect, site)`` pairs.
    perturb : float
        Largest relative perturbation of the free parameters (0.3 = +-30 %).
    rng : numpy.random.Generator
    effect_spread : float
        The effect parameters are drawn log-uniformly within
        ``nominal * exp(+-effect_spread)`` [1] (0: exactly nominal).
    measurement : nvhlib.identification.measurement.Measurement, optional
        The record's inputs, which scale the effects' nominal values
        (:mod:`nvhlib.identification.priors`); without one the effects'
        parameters are drawn as multiples of unit scales.

    Returns
    -------
    values : dict of str to float
        Every symbol of the model with the hidden effects [SI].
    truth : dict of str to float
        The perturbed free parameters and the effect parameters [SI].
    """
    model = scenario.model()
    values = dict(scenario.values)
    truth = {}
    for p in scenario.free:
        values[p.name] = p.nominal * (1 + perturb * rng.uniform(-1, 1))
        truth[p.name] = values[p.name]
    for effect, site in hidden:
        if measurement is None:
            model, extra, fixed = get_effect(effect).apply(model, site)
        else:
            model, extra, fixed = effect_parameters(scenario, measurement, model, effect, site)
        values.update(fixed)
        for p in extra:
            v = p.nominal * math.exp(rng.uniform(-effect_spread, effect_spread))
            values[p.name] = float(np.clip(v, p.lower * 1.05, p.upper / 1.05))
            truth[p.name] = values[p.name]
    return values, truth


def make_record(
    scenario,
    hidden=(),
    time=6.0,
    noise=0.02,
    perturb=0.3,
    seed=0,
    substeps=16,
    effect_spread=0.25,
    engine="reference",
    forms=None,
):
    """Simulate a synthetic measurement record of a scenario.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
    hidden : sequence of tuple of str
        ``(effect, site)`` pairs the record contains and the scenario's model lacks.
    time : float or array_like
        Record length [s] (sampled at the scenario's ``sample_rate`` from 0),
        or the sample times [s].
    noise : float
        Standard deviation of the white noise on each output, relative to the
        standard deviation of the noise-free output [1]; where the scenario's
        ``noise_floor`` of a channel is larger, that is used instead (0 gives
        noise-free records).
    perturb : float
        Largest relative perturbation of the free parameters from nominal [1].
    seed : int
        Seed of ``numpy.random.default_rng`` (excitation, parameters, noise).
    substeps : int
        Sub-steps per sample of the simulation (``engine="fitting"`` only).
    effect_spread : float
        Log-uniform spread of the hidden effects' parameters about their
        nominal values (see :func:`true_values`) [1].
    engine : {"reference", "fitting"}
        Simulator: the independent reference (default;
        :func:`nvhlib.identification.reference.scenario_record`, Radau with
        located events, started in steady state under the initial load of
        the excitation; ``time`` must be a length or the samples 0, 1/fs,
        ...), or the fits' own (``substeps`` applies, the record starts
        about its first sample).  The reference knows the effects
        ``gear_lash``, ``coulomb_friction``, ``nonlinear_stiffness`` (its
        knee spring), ``cubic_stiffness``, ``tire_compliance``,
        ``clutch_stick_slip``, ``engine_mount_compliance`` and ``hooke_joint``.
    forms : dict of str to str, optional
        Hidden effect -> a law of another form than the candidate's
        (:data:`LAW_FORMS`: ``{"nonlinear_stiffness": "cubic"}``,
        ``{"coulomb_friction": "stiction"}``, ``{"gear_lash":
        "pulling_contact"}``), made by the reference; the truth's
        ``parameters`` are then those the form was built from.

    Returns
    -------
    nvhlib.identification.measurement.Measurement
        In SI units; ``metadata["synthetic"]`` holds how it was made
        (``"truth"``: hidden effects and true parameter values;
        ``"engine"`` and ``"start"``: which simulator, and where it started).

    Raises
    ------
    ValueError
        For an unknown ``engine``, an effect the reference has no law for, or
        an unknown form (or ``forms`` with ``engine="fitting"``).

    Examples
    --------
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> rec = make_record(get_scenario("quarter_car"), time=1.0, seed=3)
    >>> rec.metadata["synthetic"]["truth"]["hidden"]
    []
    >>> len(rec.time)
    200
    """
    if engine not in ("fitting", "reference"):
        raise ValueError(f"make_record: engine must be 'fitting' or 'reference', got {engine!r}")
    if forms and engine != "reference":
        raise ValueError("make_record: law forms are made by the reference (engine='reference')")
    rng = np.random.default_rng(seed)
    if np.ndim(time) == 0:
        time = np.arange(int(round(float(time) * scenario.sample_rate))) / scenario.sample_rate
    time = np.asarray(time, float)
    duration = float(time[-1] - time[0] + (time[1] - time[0]))
    excitation = scenario.excitation(time, rng)
    units = {"time": "s"}
    units.update({ch: u for ch, (_n, u) in scenario.inputs.items()})
    units.update({ch: u for ch, (_s, _f, u) in scenario.outputs.items()})
    zeros = {ch: np.zeros_like(time) for ch in scenario.outputs}
    draft = Measurement(time, excitation, zeros, units, scenario=scenario.name)
    values, truth = true_values(scenario, list(hidden), perturb, rng, effect_spread, draft)
    if engine == "reference":
        laws = _reference_laws(scenario, hidden, values, forms, draft)
        rec = _reference_record(scenario, laws, values, time, noise, seed)
        how = rec.metadata["synthetic"]
        how.update(generator="nvhlib.identification.synthetic.make_record", engine="reference")
        how.update(start=how["operating_point"]["start"], perturbation_relative=perturb)
        how["effect_spread_log"] = effect_spread
        how["truth"].update({"effects": [list(h) for h in hidden], "parameters": truth})
        how["truth"]["forms"] = dict(forms or {})
        return rec
    how = {
        "generator": "nvhlib.identification.synthetic.make_record",
        "seed": seed,
        "duration_s": duration,
        "noise_relative": noise,
        "perturbation_relative": perturb,
        "effect_spread_log": effect_spread,
        "substeps": substeps,
        "engine": "fitting",
        "start": "first_sample",
        "truth": {
            "hidden": [list(h) for h in hidden],
            "parameters": {k: float(v) for k, v in truth.items()},
        },
    }
    return _fitting_record(scenario, hidden, values, draft, noise, substeps, rng, how)


def _fitting_record(scenario, hidden, values, draft, noise, substeps, rng, how):
    """The record of a truth made by the fits' own simulator, about its first sample."""
    time, excitation, units = draft.time, draft.inputs, draft.units
    problem = build_problem(
        scenario, draft, effects=list(hidden), parameters=values, start="first_sample"
    )
    # the record starts in steady state at the operating speed: the draft's
    # velocity channels carry it, and the simulation adds the deviations
    for ch, level in _operating_outputs(scenario, problem.model, values).items():
        draft.outputs[ch] = draft.outputs[ch] + level
    clean = problem.simulate(values, substeps=substeps)
    noisy = {}
    for ch in scenario.outputs:
        y = clean.output(ch)
        sd = noise * np.std(y)
        if noise > 0:  # a real sensor reads its own noise even where nothing moves
            sd = max(sd, scenario.noise_floor.get(ch, 0.0))
        noisy[ch] = y + sd * rng.standard_normal(time.size)
    return Measurement(
        time,
        excitation,
        noisy,
        units,
        scenario=scenario.name,
        metadata={"synthetic": how, "description": f"SYNTHETIC record of scenario {scenario.name}"},
    )


#: Effect of the diagnosis -> how the reference simulator writes it, from the true values.
_REFERENCE_LAWS = {
    "gear_lash": lambda ref, site, v: ref.GearLash(site, gap=v[f"b_{site}"]),
    "coulomb_friction": lambda ref, site, v: ref.CoulombFriction(site, level=v[f"Tf_{site}"]),
    "nonlinear_stiffness": lambda ref, site, v: ref.KneeSpring(
        site, knee=v[f"knee_{site}"], ratio=v[f"alpha_{site}"]
    ),
    "tire_compliance": lambda ref, site, v: ref.TyreCompliance(
        site, inertia=v["J_wheel"], stiffness=v["k_tire"], damping=v["c_tire"]
    ),
    "clutch_stick_slip": lambda ref, site, v: ref.StickSlipClutch(
        site, capacity=v[f"kappa_{site}"], static_ratio=v[f"rs_{site}"], signal="F_c"
    ),
    "cubic_stiffness": lambda ref, site, v: ref.CubicSpring(site, coefficient=v[f"k3_{site}"]),
    # the housing inertia is one the effect fixes (not calibrated), a value all the same
    "engine_mount_compliance": lambda ref, site, v: ref.EngineMount(
        site, inertia=v["J_housing"], stiffness=v["k_mount"], damping=v["c_mount"]
    ),
    "hooke_joint": lambda ref, site, v: ref.HookeJoint(
        site, angle=v[f"beta_{site}"], phase=v[f"phase_{site}"]
    ),
}


def _cubic_like_knee(ref, site, v, scale):
    """A cubic hardening with the knee spring's extra force at the site's peak deflection."""
    k, knee, ratio = scale.stiffness, v[f"knee_{site}"], v[f"alpha_{site}"]
    peak = max(scale.peak_deflection, 1.5 * knee)  # a knee beyond the peak: still harden
    return ref.CubicSpring(site, coefficient=ratio * k * (peak - knee) / peak**3)


#: Laws of a different form from the candidate's, for model-form tolerance:
#: effect -> form -> how the reference writes it (true values, the site's scales).
#: The candidate of the effect is still the right answer for each (ours).
LAW_FORMS = {
    "nonlinear_stiffness": {
        # smooth k3 delta^3 where the candidate has a knee
        "cubic": _cubic_like_knee,
    },
    "coulomb_friction": {
        # breakaway 1.5 x the sliding level where the candidate has one level
        "stiction": lambda ref, site, v, scale: ref.CoulombFriction(
            site, level=v[f"Tf_{site}"], static=1.5 * v[f"Tf_{site}"]
        ),
    },
    "gear_lash": {
        # contact damping that may pull where the candidate's contact never pulls
        "pulling_contact": lambda ref, site, v, scale: ref.GearLash(
            site, gap=v[f"b_{site}"], clip=False
        ),
    },
}


def _reference_laws(scenario, hidden, values, forms, draft):
    """The reference's laws of the hidden effects (in the form asked for, if any)."""
    from nvhlib.identification import reference
    from nvhlib.identification.priors import effect_scale

    forms = dict(forms or {})
    unknown = sorted(set(forms) - {e for e, _s in hidden})
    if unknown:
        raise ValueError(f"make_record: forms for effects that are not hidden: {unknown}")
    laws = []
    for effect, site in hidden:
        if effect not in _REFERENCE_LAWS:
            raise ValueError(
                f"make_record(engine='reference'): the reference simulator has no law for "
                f"effect {effect!r} (it knows {', '.join(_REFERENCE_LAWS)})"
            )
        if effect not in forms:
            laws.append(_REFERENCE_LAWS[effect](reference, site, values))
            continue
        known = LAW_FORMS.get(effect, {})
        if forms[effect] not in known:
            raise ValueError(
                f"make_record: no form {forms[effect]!r} of effect {effect!r} "
                f"(known: {sorted(known) or 'none'})"
            )
        scale = effect_scale(scenario, draft, site)
        laws.append(known[forms[effect]](reference, site, values, scale))
    return laws


def _reference_record(scenario, laws, values, time, noise, seed):
    """The record of a truth made by the independent reference simulator."""
    from nvhlib.identification import reference

    fs = scenario.sample_rate
    duration = time.size / fs
    if not np.allclose(time, np.arange(time.size) / fs, rtol=0, atol=1e-9 / fs):
        raise ValueError(
            "make_record(engine='reference'): time must be a record length [s] (or the "
            f"samples 0, 1/{fs:g}, ... of the scenario's rate)"
        )
    base = set(scenario.model().symbols)
    own = {k: v for k, v in values.items() if k in {str(s) for s in base}}
    return reference.scenario_record(
        scenario, laws, duration=duration, seed=seed, noise=noise, values=own
    )


def write_book_records(folder=None, time=5.0):
    """Regenerate the book's records (``data/measurements/<stem>.csv`` + ``.json``).

    Parameters
    ----------
    folder : str or pathlib.Path, optional
        Target folder (default ``data/measurements`` of the repository).
    time : float
        Record length [s] (5 s keeps the book's diagnosis chapter fast; the
        test suite finds every effect of these records in 4 s records).

    Returns
    -------
    list of pathlib.Path
        The CSV files written.
    """
    from nvhlib.identification.scenarios import get_scenario

    folder = Path(folder) if folder else RECORDS_FOLDER
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for stem, (name, hidden, seed) in BOOK_RECORDS.items():
        rec = make_record(get_scenario(name), hidden, time=time, seed=seed)
        path, _ = save_measurement(folder / f"{stem}.csv", rec, overwrite=True)
        written.append(path)
    return written


def load_book_record(stem, folder=None):
    """Load one of the book's records with its scenario's channels checked.

    Parameters
    ----------
    stem : str
        File stem in ``data/measurements`` (``"tipin_A"``).
    folder : str or pathlib.Path, optional
        Folder of the records (default :data:`RECORDS_FOLDER`).

    Returns
    -------
    scenario : nvhlib.identification.scenarios.Scenario
        The registered scenario named in the record's sidecar.
    measurement : nvhlib.identification.measurement.Measurement
        The record in SI units, with its sidecar's metadata.

    Raises
    ------
    ValueError
        For a missing file (naming it) or a record that lacks a channel.

    Examples
    --------
    >>> sc, rec = load_book_record("ride_B")
    >>> sc.name, sorted(rec.outputs)
    ('quarter_car', ['a_b', 'd_s'])
    """
    from nvhlib.identification.measurement import load_measurement
    from nvhlib.identification.scenarios import get_scenario

    path = (Path(folder) if folder else RECORDS_FOLDER) / f"{stem}.csv"
    if not path.is_file():
        raise ValueError(f"no record {path} (book records: {', '.join(BOOK_RECORDS)})")
    raw = load_measurement(path)
    scenario = get_scenario(raw.scenario)
    return scenario, load_measurement(path, expected=scenario.expected())


def _operating_outputs(scenario, model, values):
    """Velocity channels at the operating point: rigid-body rotation at the operating speed."""
    from nvhlib.linear.system import LinearSystem

    if scenario.speed is None:
        return {}
    lin = LinearSystem(model, values)
    v0 = rigid_velocity(model, values, scenario.speed[1], scenario.operating_speed, lin=lin)
    out = {}
    for ch, (_s, scale, _u) in scenario.outputs.items():
        spec = scenario.output_spec(ch, model)
        if spec.startswith("velocity:"):
            out[ch] = float(scale * (lin.output_map([spec]).Yv @ v0)[0])
    return out
