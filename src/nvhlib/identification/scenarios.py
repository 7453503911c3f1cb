"""Scenarios: a model, its measured channels and free parameters, and candidate effects.

A :class:`Scenario` is everything the diagnosis needs to know about a test:

* a model factory (built with :class:`nvhlib.core.model.Model`) and a value for
  every symbol;
* the measured **inputs** (channel -> model input, SI unit) and **outputs**
  (channel -> model output specification, scale, SI unit);
* the **free parameters** to calibrate, with nominal values and bounds;
* the **candidate effects** that apply (effect name and site);
* the operating point: which output channel carries the rotation speed, so
  that speeds are compared as deviations and the Hooke joint knows the
  absolute shaft angle;
* an excitation generator for synthetic records.

Three scenarios are derived from the book's papers (reduced models, our
parameter values, documented in :data:`SCENARIOS`); their nominal values and
the source of each are in ``data/parameters/scenario_<name>.json``.
:func:`register_scenario` adds a user's own.  All values are SI.

This module is longer than 500 lines because it also declares the book's
three scenarios (channels, bounds and sources of every free parameter),
which read as data next to the class that checks them.
"""

import math
from dataclasses import dataclass, field, replace
from functools import cache

import numpy as np

from nvhlib.core.model import Model, Motion
from nvhlib.core.parameters import load_parameters
from nvhlib.identification.effects import FreeParameter, get_effect
from nvhlib.identification.priors import check_overrides

__all__ = ["Scenario", "SCENARIOS", "GROUND", "register_scenario", "get_scenario"]

#: Output alternative of a sensor on a body the model holds fixed: it reads zero.
GROUND = "ground"


@dataclass
class Scenario:
    """A model with its measured channels, free parameters and candidates.

    Attributes
    ----------
    name : str
        Identifier.
    title : str
        One line.
    factory : callable
        ``factory() -> Model`` (top level, so worker processes can rebuild it).
    values : dict of str to float
        A value for every model symbol [SI].
    inputs : dict of str to tuple
        Channel -> ``(model input, SI unit)``.
    outputs : dict of str to tuple
        Channel -> ``(output specification, scale, SI unit)``: the channel is
        ``scale`` times the model output.  The specification may be a tuple
        of alternatives, tried in order, for a sensor whose body only some
        models have: ``("velocity:wheel", "velocity:vehicle")`` reads the
        wheel where an effect has added one, and the vehicle (whose hub the
        wheel is) where not; the alternative ``"ground"`` stands for a
        sensor on a body the model holds fixed, which reads zero
        (``("acceleration:housing", "ground")``: an accelerometer on the
        powertrain, which a model with a grounded engine keeps still).
        With an operating ``speed``, velocity channels are compared as
        deviations from their initial value (the records start in steady
        state); without one they are compared as they are (a record from rest).
    free : list of FreeParameter
        Parameters to calibrate.
    candidates : list of tuple of str
        ``(effect, site)`` pairs; ``("none", "model")`` is always added.
    speed : tuple or None
        ``(output channel, rigid-body DOF)``: the channel whose initial value
        is the operating speed of that DOF (it sets the rigid-body rotation
        of the whole driveline: the Hooke joint's absolute angle, and the
        operating point of synthetic records); ``None`` if no channel
        carries an operating speed.  With a speed, every velocity channel is
        compared as a deviation from its initial value.
    excitation : callable or None
        ``excitation(time, rng) -> dict`` of input channels for synthetic records.
    operating_speed : float
        Speed of the ``speed`` channel at the operating point [rad/s].
    paper : str
        Citation key of the source paper.
    notes : str
        How the reduced model relates to the paper's.
    sample_rate : float
        Sample rate of synthetic records [Hz].
    sources : dict of str to str
        Source of each nominal value.
    noise_floor : dict of str to float
        Channel -> standard deviation of the sensor's own noise [SI unit of
        the channel]; synthetic records use it where it exceeds the relative
        noise (a channel that does not move still reads noise).
    reference_level : dict of str to float
        Channel -> typical standard deviation of the channel when it moves
        [SI unit of the channel].  Residuals and NRMSE are normalised by the
        larger of the measured standard deviation and this level, so that a
        channel that reads little more than its own noise in some record (a
        powertrain accelerometer where the engine hardly moves) weighs no more
        than the others.
    effect_priors : dict of str to dict
        Effect parameter name -> any of ``nominal``, ``lower``, ``upper``
        [SI]: replaces what the effect derives from the model and the record
        (:mod:`nvhlib.identification.priors`), e.g.
        ``{"b_driveshaft": {"lower": 0.01, "upper": 0.2}}``.
    """

    name: str
    title: str
    factory: object
    values: dict
    inputs: dict
    outputs: dict
    free: list
    candidates: list
    speed: object = None
    excitation: object = None
    operating_speed: float = 0.0
    paper: str = ""
    notes: str = ""
    sample_rate: float = 200.0
    sources: dict = field(default_factory=dict)
    noise_floor: dict = field(default_factory=dict)
    reference_level: dict = field(default_factory=dict)
    effect_priors: dict = field(default_factory=dict)

    def __post_init__(self):
        if ("none", "model") not in self.candidates:
            self.candidates = [("none", "model"), *self.candidates]
        model = self.factory()
        missing = sorted({str(s) for s in model.symbols} - set(self.values))
        if missing:
            raise ValueError(f"scenario {self.name!r}: no value for symbols {missing}")
        for p in self.free:
            if p.name not in self.values:
                raise ValueError(f"scenario {self.name!r}: free parameter {p.name!r} not a symbol")
        measured = {n for n, _u in self.inputs.values()}
        for effect, site in self.candidates:
            eff = get_effect(effect)
            if site not in eff.sites(model):
                raise ValueError(
                    f"scenario {self.name!r}: effect {effect!r} does not apply at {site!r}"
                )
            missing = [sig for sig in eff.signals if sig not in measured]
            if missing:
                raise ValueError(
                    f"scenario {self.name!r}: effect {effect!r} reads signals {missing}, "
                    "which no input channel measures"
                )
        known = {p.name for e, s in self.candidates for p in get_effect(e).apply(model, s)[1]}
        check_overrides(self.name, self.effect_priors, known)
        for name in model.inputs:
            if name not in [n for n, _u in self.inputs.values()]:
                raise ValueError(f"scenario {self.name!r}: model input {name!r} has no channel")
        for channel in self.outputs:
            self.output_spec(channel, model)

    def model(self):
        """Return a fresh model from the factory."""
        return self.factory()

    def output_spec(self, channel, model):
        """Return the output specification of ``channel`` that ``model`` can evaluate.

        Parameters
        ----------
        channel : str
            An output channel.
        model : nvhlib.core.model.Model
            The scenario's model, possibly with effects added.

        Returns
        -------
        str
            The first alternative that names a body, connection or input of ``model``.

        Raises
        ------
        ValueError
            If no alternative names a body or connection of the model.
        """
        spec = self.outputs[channel][0]
        options = (spec,) if isinstance(spec, str) else tuple(spec)
        for option in options:
            if _evaluable(option, model):
                return option
        raise ValueError(
            f"scenario {self.name!r}: output channel {channel!r} ({', '.join(options)}) names "
            f"nothing in model {model.name!r} (bodies {list(model.bodies)})"
        )

    def without(self, *channels):
        """Return the scenario as if some output channels had not been measured.

        What a diagnosis can find depends on the sensors: this answers "would
        I have found it without that sensor?" on the same record.

        Parameters
        ----------
        *channels : str
            Output channels to drop.

        Returns
        -------
        Scenario
            A copy named ``"<name> without <channels>"``.

        Raises
        ------
        ValueError
            For an unknown channel, or if no output would be left.

        Examples
        --------
        >>> sc = get_scenario("tipin_shuffle").without("a_pt")
        >>> sc.name, list(sc.outputs)
        ('tipin_shuffle without a_pt', ['n_e', 'n_w', 'a_x'])
        """
        unknown = [c for c in channels if c not in self.outputs]
        if unknown:
            raise ValueError(
                f"scenario {self.name!r}: no output channels {unknown} (have {list(self.outputs)})"
            )
        outputs = {c: v for c, v in self.outputs.items() if c not in channels}
        if not outputs:
            raise ValueError(f"scenario {self.name!r}: dropping {list(channels)} leaves no output")
        return replace(
            self,
            name=f"{self.name} without {', '.join(channels)}",
            outputs=outputs,
            speed=self.speed if self.speed and self.speed[0] in outputs else None,
        )

    def expected(self):
        """Channels and SI units, as ``load_measurement`` checks them."""
        return {
            "inputs": {ch: unit for ch, (_n, unit) in self.inputs.items()},
            "outputs": {ch: unit for ch, (_s, _f, unit) in self.outputs.items()},
        }

    def describe(self):
        """Return a JSON-ready description (DOFs, channels, free parameters, candidates)."""
        m = self.model()
        return {
            "name": self.name,
            "title": self.title,
            "paper": self.paper,
            "dofs": m.dof_names,
            "inputs": [
                {"channel": c, "model_input": n, "unit": u} for c, (n, u) in self.inputs.items()
            ],
            "outputs": [
                {
                    "channel": c,
                    "model_output": self.output_spec(c, m),
                    "alternatives": [s] if isinstance(s, str) else list(s),
                    "scale": f,
                    "unit": u,
                    "noise_floor": self.noise_floor.get(c, 0.0),
                    "reference_level": self.reference_level.get(c, 0.0),
                }
                for c, (s, f, u) in self.outputs.items()
            ],
            "free_parameters": [
                {
                    "name": p.name,
                    "nominal": p.nominal,
                    "lower": p.lower,
                    "upper": p.upper,
                    "unit": p.unit,
                    "source": p.source,
                }
                for p in self.free
            ],
            "candidates": [{"effect": e, "site": s} for e, s in self.candidates],
            "effect_priors": {k: dict(v) for k, v in self.effect_priors.items()},
            "notes": self.notes,
        }


SCENARIOS = {}


def register_scenario(scenario):
    """Add a scenario to :data:`SCENARIOS` (replacing one of the same name).

    Parameters
    ----------
    scenario : Scenario
    """
    if not isinstance(scenario, Scenario):
        raise ValueError(f"register_scenario: expected a Scenario, got {type(scenario).__name__}")
    SCENARIOS[scenario.name] = scenario


def get_scenario(name):
    """Return a registered scenario.

    Raises
    ------
    ValueError
        For an unknown name, listing the known ones.
    """
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r} (known: {', '.join(sorted(SCENARIOS))})")
    return SCENARIOS[name]


def _evaluable(spec, model):
    """Whether ``spec`` names a body, connection or input that ``model`` has."""
    if spec == GROUND:
        return True
    kind, _, target = spec.rpartition(":")
    if kind in ("force", "deformation"):
        return target in model.elements
    if kind == "input":
        return target in model.inputs
    return target.partition(".")[0] in model.bodies


# -- the book's scenarios ------------------------------------------------------
def tipin_model():
    """Reduced tip-in/tip-out driveline (after Enwall & Sjogren 1999), grounded engine.

    ::

        T_e -> [engine J_e] --k_c,c_c-- [gearbox J_g] =i= [final J_f]
               (clutch damper)          (gear ratio i)
               --k_d,c_d-- [vehicle J_v] --c_v-- ground
               (drive shafts) (m r^2)   (road load)

    Returns
    -------
    nvhlib.core.model.Model
    """
    m = Model("tipin_driveline", "reduced tip-in driveline, engine grounded")
    Je, Jg, Jf, Jv, kc, cc, kd, cd, cv, i = m.parameters("J_e J_g J_f J_v k_c c_c k_d c_d c_v i")
    m.add_body("engine", label="engine", theta=Je)
    m.add_body("gearbox", label="gearbox", theta=Jg)
    m.add_body("final", label="final drive", theta=Jf)
    m.add_body("vehicle", label="vehicle", theta=Jv)
    m.add_shaft("clutch_damper", "engine", "gearbox", k=kc, c=cc)
    m.add_gear_pair("gear", "gearbox", "final", ratio=i)
    m.add_shaft("driveshaft", "final", "vehicle", k=kd, c=cd)
    m.add_damper("road_load", "vehicle", None, c=cv)
    m.add_torque("T_e", on="engine")
    return m


def clutch_model():
    """Reduced clutch driveline (after Crowther et al. 2004), clutch locked.

    ::

        T_e -> [engine J_e] --k_cl (clutch)-- [gearbox J_g] =i= [final J_f] --k_d-- [vehicle J_v]

    The clamp force ``F_c`` is measured but the locked clutch does not use
    it; the ``clutch_stick_slip`` effect reads it as a signal.

    Returns
    -------
    nvhlib.core.model.Model
    """
    m = Model("clutch_driveline", "reduced clutch driveline, clutch locked")
    Je, Jg, Jf, Jv, kcl, ccl, kd, cd, cv, i = m.parameters(
        "J_e J_g J_f J_v k_cl c_cl k_d c_d c_v i"
    )
    m.add_body("engine", label="engine", theta=Je)
    m.add_body("gearbox", label="gearbox", theta=Jg)
    m.add_body("final", label="final drive", theta=Jf)
    m.add_body("vehicle", label="vehicle", theta=Jv)
    m.add_connection("clutch", "engine", "gearbox", k=kcl, c=ccl, kind="clutch")
    m.add_gear_pair("gear", "gearbox", "final", ratio=i)
    m.add_shaft("driveshaft", "final", "vehicle", k=kd, c=cd)
    m.add_damper("road_load", "vehicle", None, c=cv)
    m.add_torque("T_e", on="engine")
    return m


def quarter_car_model():
    """Quarter car on a measured road (after Nickmehr 2011, ch. 6).

    ::

        [body m_b] --k_s,c_s (suspension)-- [wheel m_w] --k_t (tyre)-- road z_r

    Returns
    -------
    nvhlib.core.model.Model
    """
    m = Model("quarter_car_ride", "quarter car, linear suspension")
    mb, mw, ks, cs, kt = m.parameters("m_b m_w k_s c_s k_t")
    m.add_body("body", label="body", z=mb)
    m.add_body("wheel", label="wheel", z=mw)
    m.add_connection("suspension", "body", "wheel", k=ks, c=cs, kind="spring")
    m.add_spring("tyre", "wheel", Motion("z_r"), k=kt, kind="tire")
    return m


def _tipin_excitation(time, rng):
    """Engine torque for tip-in/tip-out: ramps through zero so the lash is crossed."""
    T = np.zeros_like(time)
    levels = [(0.4, 120.0), (1.9, -40.0), (3.1, 160.0), (4.4, -30.0), (5.3, 90.0)]
    levels = [(t0 * time[-1] / 6.0, lv * rng.uniform(0.85, 1.15)) for t0, lv in levels]
    prev = 10.0
    for t0, level in levels:
        ramp = np.clip((time - t0) / 0.08, 0.0, 1.0)
        T = np.where(time >= t0, prev + (level - prev) * ramp, T) if t0 > 0 else T
        prev = level
    T = np.where(time < levels[0][0], 10.0, T)
    return {"T_e": T}


def _clutch_excitation(time, rng):
    tip = _tipin_excitation(time, rng)["T_e"] * 1.3
    F = 4000.0 - 1800.0 * np.exp(-0.5 * ((time - time[-1] * 0.55) / (0.12 * time[-1])) ** 2)
    F = F * rng.uniform(0.95, 1.05)
    return {"T_e": tip, "F_c": F}


def _road_excitation(time, rng):
    """Band-limited random road (class C like, 0.5-25 Hz at 20 m/s) plus two bumps."""
    from scipy.signal import butter, sosfiltfilt

    fs = 1.0 / (time[1] - time[0])
    sos = butter(2, [0.5, 25.0], btype="band", fs=fs, output="sos")
    z = sosfiltfilt(sos, rng.standard_normal(time.size))
    z = 0.006 * z / np.std(z)
    for tb in (0.3 * time[-1], 0.7 * time[-1]):
        z += 0.035 * np.exp(-0.5 * ((time - tb) / 0.03) ** 2)
    return {"z_r": z}


def _nominal(name, factory):
    """Nominal values of a scenario, ``data/parameters/scenario_<name>.json`` [SI].

    The file is checked against the scenario's model: keys, and each value
    with the kind the model gives its symbol.
    """
    params = load_parameters(f"scenario_{name}")
    params.check_against(factory())
    return params.values()


def _sensor(name, channel, key):
    """A sensor value of a scenario, from the ``sensors`` object of its parameter file."""
    path, sensors = _sensors(name)
    try:
        return float(sensors[channel][key])
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{path}: sensors.{channel}.{key} is missing or not a number") from None


@cache
def _sensors(name):
    """Path and ``sensors`` object of ``data/parameters/scenario_<name>.json`` (read once)."""
    from nvhlib.core.jsonio import read_json
    from nvhlib.core.parameters import ParameterError, data_dir

    path = data_dir() / "parameters" / f"scenario_{name}.json"
    return path, read_json(path, "parameter file", ParameterError).get("sensors", {})


def _sources(name):
    """Source of every nominal value of a scenario."""
    return {k: p.source for k, p in load_parameters(f"scenario_{name}").parameters.items()}


_TIPIN = _nominal("tipin_shuffle", tipin_model)
_CLUTCH = _nominal("clutch_stickslip", clutch_model)
_RIDE = _nominal("quarter_car", quarter_car_model)

register_scenario(
    Scenario(
        name="tipin_shuffle",
        title="Tip-in/tip-out shuffle, 2nd gear, reduced 4-DOF driveline with grounded engine",
        factory=tipin_model,
        values=_TIPIN,
        sources=_sources("tipin_shuffle"),
        inputs={"T_e": ("T_e", "N*m")},
        outputs={
            "n_e": ("velocity:engine", 1.0, "rad/s"),
            "n_w": (("velocity:wheel", "velocity:vehicle"), 1.0, "rad/s"),
            "a_x": ("acceleration:vehicle", _sensor("tipin_shuffle", "a_x", "scale"), "m/s^2"),
            "a_pt": (
                ("acceleration:housing", GROUND),
                _sensor("tipin_shuffle", "a_pt", "scale"),
                "m/s^2",
            ),
        },
        noise_floor={"a_pt": _sensor("tipin_shuffle", "a_pt", "noise_floor")},
        reference_level={"a_pt": _sensor("tipin_shuffle", "a_pt", "reference_level")},
        free=[
            FreeParameter(
                "k_c",
                _TIPIN["k_c"],
                500.0,
                2000.0,
                "N*m/rad",
                (),
                "clutch damper, 9-35 N m/deg (ours)",
            ),
            FreeParameter(
                "k_d",
                _TIPIN["k_d"],
                7500.0,
                30000.0,
                "N*m/rad",
                (),
                "two drive shafts plus hubs at the wheels (ours)",
            ),
            FreeParameter(
                "c_d",
                _TIPIN["c_d"],
                15.0,
                60.0,
                "N*m*s/rad",
                (),
                "shuffle damping ratio 0.014-0.056 over the bounds (ours)",
            ),
            FreeParameter(
                "c_v", _TIPIN["c_v"], 2.5, 10.0, "N*m*s/rad", (), "road load linearised at 50 km/h"
            ),
        ],
        candidates=[
            ("gear_lash", "driveshaft"),
            ("engine_mount_compliance", "T_e"),
            ("tire_compliance", "driveshaft"),
            ("hooke_joint", "driveshaft"),
            ("nonlinear_stiffness", "clutch_damper"),
            ("cubic_stiffness", "clutch_damper"),
            ("coulomb_friction", "clutch_damper"),
        ],
        speed=("n_e", "engine"),
        excitation=_tipin_excitation,
        operating_speed=2000.0 * math.pi / 30.0,
        paper="enwall_sjogren_1999",
        notes="Enwall & Sjogren's 7-DOF Volvo 850 model reduced to engine, gearbox, final drive "
        "and "
        "vehicle (the first, shuffle, mode is what matters, their ch. 7); tyre, engine block "
        "and lash removed so that they can be found. Wheel-referred vehicle inertia m r^2 with "
        "m = 1500 kg, r = 0.3 m; the output a_x = r * vehicle angular acceleration. Measured: "
        "engine speed, wheel speed (ABS), seat-rail acceleration and a powertrain accelerometer "
        "(which the grounded engine keeps still); see the 'sensors' object of "
        "data/parameters/scenario_tipin_shuffle.json.",
    )
)

register_scenario(
    Scenario(
        name="clutch_stickslip",
        title="Locked clutch under tip-in with a clamp-force dip, reduced 4-DOF driveline",
        factory=clutch_model,
        values=_CLUTCH,
        sources=_sources("clutch_stickslip"),
        inputs={"T_e": ("T_e", "N*m"), "F_c": ("F_c", "N")},
        outputs={
            "n_e": ("velocity:engine", 1.0, "rad/s"),
            "n_g": ("velocity:gearbox", 1.0, "rad/s"),
        },
        free=[
            FreeParameter(
                "k_d", _CLUTCH["k_d"], 6000.0, 24000.0, "N*m/rad", (), "drive shafts (ours)"
            ),
            FreeParameter(
                "c_d", _CLUTCH["c_d"], 12.5, 50.0, "N*m*s/rad", (), "drive shafts (ours)"
            ),
            FreeParameter(
                "k_cl",
                _CLUTCH["k_cl"],
                2500.0,
                10000.0,
                "N*m/rad",
                (),
                "locked clutch and input shaft (ours, Crowther et al. Table 4 order)",
            ),
            FreeParameter("c_v", _CLUTCH["c_v"], 2.5, 10.0, "N*m*s/rad", (), "road load (ours)"),
        ],
        candidates=[
            ("clutch_stick_slip", "clutch"),
            ("gear_lash", "driveshaft"),
            ("nonlinear_stiffness", "driveshaft"),
            ("cubic_stiffness", "driveshaft"),
        ],
        speed=("n_e", "engine"),
        excitation=_clutch_excitation,
        operating_speed=1500.0 * math.pi / 30.0,
        paper="crowther_fisita2004",
        notes="Crowther et al.'s clutch-engagement driveline reduced to four inertias with the "
        "clutch "
        "locked (a stiff torsional link); the clamp force is measured. Their stick-slip "
        "friction and final-drive lash are left out so that they can be found.",
    )
)

register_scenario(
    Scenario(
        name="quarter_car",
        title="Quarter car on a measured road, linear suspension",
        factory=quarter_car_model,
        values=_RIDE,
        sources=_sources("quarter_car"),
        inputs={"z_r": ("z_r", "m")},
        outputs={
            "a_b": ("acceleration:body", 1.0, "m/s^2"),
            "d_s": ("deformation:suspension", 1.0, "m"),
        },
        free=[
            FreeParameter(
                "k_s", _RIDE["k_s"], 10000.0, 40000.0, "N/m", (), "ours, body bounce 1.1 Hz"
            ),
            FreeParameter(
                "c_s", _RIDE["c_s"], 750.0, 3000.0, "N*s/m", (), "ours, damping ratio 0.23"
            ),
            FreeParameter(
                "k_t", _RIDE["k_t"], 90000.0, 360000.0, "N/m", (), "ours, wheel hop 11 Hz"
            ),
        ],
        candidates=[
            ("nonlinear_stiffness", "suspension"),
            ("cubic_stiffness", "suspension"),
            ("coulomb_friction", "suspension"),
        ],
        excitation=_road_excitation,
        paper="nickmehr_2011",
        notes="Nickmehr's quarter car without the seat; our values (quarter of a 1600 kg car). A "
        "bump stop and strut friction are absent so that they can be found.",
    )
)
