"""The candidate effects: each one a transformation of a model with its own parameters.

An :class:`Effect` knows where in a model it can act (its *sites*: a
connection, or the ground reaction of an input) and returns a new model
with the effect added plus the free parameters it brings (nominal value,
bounds, unit, source of the typical range).  The original model is never
modified.  :data:`EFFECTS` holds the library; :func:`register_effect` adds
a user's own.

This module is longer than 500 lines because each effect's transformation
stands next to its priors and its entry in the library, one effect after the
other: splitting them would separate a prior from the model change it scales.
"""

import copy
import math
from dataclasses import dataclass

import sympy as sp
from sympy.physics.mechanics import dynamicsymbols

from nvhlib.core.elements import Connection, Input
from nvhlib.errors import ModelError
from nvhlib.identification.priors import (  # FreeParameter: re-exported, where users find it
    EffectScale,
    FreeParameter,
    scaled_parameter,
)
from nvhlib.nonlinear.elements import (
    CoulombFriction,
    HookeJoint,
    Lash,
    PolynomialSpring,
    ProgressiveSpring,
    StickSlipClutch,
)

__all__ = ["Effect", "EFFECTS", "register_effect", "get_effect"]


@dataclass
class Effect:
    """A candidate physical effect.

    Attributes
    ----------
    name : str
        Identifier (``"gear_lash"``).
    title : str
        One line for tables.
    signature : str
        What it leaves in the residual, in words.
    sites : callable
        ``sites(model) -> list of str``: where it can act in a model.
    transform : callable
        ``transform(model, site, scale) -> (Model, list of FreeParameter, dict of fixed
        values)``: the transformed model (a copy), the parameters it brings to
        calibrate and the values of new parameters that are not calibrated
        [SI]; ``scale`` is the site's
        :class:`~nvhlib.identification.priors.EffectScale`, of which every
        nominal value and bound is a multiple.
    signals : tuple of str
        Measured signals the effect reads besides the model inputs
        (``clutch_stick_slip`` reads the clamp force ``F_c`` [N]); a scenario
        that lists the effect must measure them.
    """

    name: str
    title: str
    signature: str
    sites: object
    transform: object
    signals: tuple = ()

    def apply(self, model, site, scale=None):
        """Return the model with the effect at ``site`` and its free parameters.

        Parameters
        ----------
        model : nvhlib.core.model.Model
        site : str
            One of :meth:`sites`.
        scale : nvhlib.identification.priors.EffectScale, optional
            Load, deflection, stiffness and inertia scales of the site on a
            record (:func:`nvhlib.identification.priors.effect_scale`); by
            default every scale is 1, so that nominal values and bounds read
            as multiples of their scale.

        Returns
        -------
        model : nvhlib.core.model.Model
            A new model (the argument is not modified).
        free : list of FreeParameter
        fixed : dict of str to float
            Values of new parameters that are not calibrated [SI].

        Raises
        ------
        nvhlib.core.model.ModelError
            If the effect does not apply at ``site``.
        """
        if site not in self.sites(model):
            raise ModelError(
                f"effect {self.name!r} does not apply at {site!r} in model {model.name!r} "
                f"(sites: {self.sites(model)})"
            )
        return self.transform(model, site, EffectScale() if scale is None else scale)


def register_effect(effect):
    """Add an effect to :data:`EFFECTS` (replacing one of the same name).

    Parameters
    ----------
    effect : Effect
    """
    if not isinstance(effect, Effect):
        raise ValueError(f"register_effect: expected an Effect, got {type(effect).__name__}")
    EFFECTS[effect.name] = effect


def get_effect(name):
    """Return an effect by name.

    Raises
    ------
    ValueError
        For an unknown name, listing the known ones.
    """
    if name not in EFFECTS:
        raise ValueError(f"unknown effect {name!r} (known: {', '.join(EFFECTS)})")
    return EFFECTS[name]


# -- sites -------------------------------------------------------------------
def _connections(kinds, need_k=True):
    def sites(model):
        return [
            e.name
            for e in model.elements.values()
            if isinstance(e, Connection)
            and e.kind in kinds
            and (e.k is not None or not need_k)
            and not isinstance(e.a, tuple)
        ]

    return sites


def _rot_connections(model, kinds):
    out = []
    for name in _connections(kinds)(model):
        e = model.elements[name]
        body = e.a.partition(".")[0] if isinstance(e.a, str) else None
        if body in model.bodies and "theta" in model.bodies[body].coordinates:
            out.append(name)
    return out


def _none_sites(model):
    return ["model"]


def _mount_sites(model):
    # a torque input whose reaction goes to ground, and a rotational shaft through a gear
    out = []
    for e in model.elements.values():
        if isinstance(e, Input) and isinstance(e.on, str):
            body = e.on.partition(".")[0]
            if body in model.bodies and "theta" in model.bodies[body].coordinates:
                out.append(e.name)
    return out if _rot_connections(model, ("shaft",)) else []


def _tire_sites(model):
    out = []
    for e in model.elements.values():
        if isinstance(e, Connection) and e.kind == "shaft" and isinstance(e.b, str):
            body = e.b.partition(".")[0]
            if body in model.bodies and model.bodies[body].label == "vehicle":
                out.append(e.name)
    return out


def _clutch_sites(model):
    return _rot_connections(model, ("clutch",))


def _force_inputs(model):
    return [e.name for e in model.elements.values() if isinstance(e, Input)]


# -- transformations -----------------------------------------------------------
# Every nominal value and bound is a multiple of a scale of the site on the record
# (nvhlib.identification.priors.EffectScale): no machine-size constant.  The
# multiples are ours; each was chosen so that the book's car scenarios get the
# ranges an NVH engineer would search, and they hold for any machine size.
_DEG = ("deg", 57.29577951308232)


def _copy(model, suffix):
    return model.copy(f"{model.name}__{suffix}")


def _none(model, site, scale):
    return _copy(model, "none"), [], {}


def _lash(model, site, scale):
    e = model.elements[site]
    b = sp.Symbol(f"b_{site}", real=True)
    new = _copy(model, f"lash_{site}")
    new.replace_element(Lash(site, e.a, e.b, k=e.k, backlash=b, c=e.c, extra=e.extra))
    unit, display = ("m", ("mm", 1e3)) if model.is_translational(e.a) else ("rad", _DEG)
    free = [
        scaled_parameter(
            b.name,
            scale.deflection,
            "RMS deflection",
            (0.65, 0.08, 2.5),
            unit,
            display,
            "total lash, a play comparable with the elastic deflection it interrupts",
        )
    ]
    return new, free, {}


def _coulomb(model, site, scale):
    e = model.elements[site]
    T = sp.Symbol(f"Tf_{site}", real=True)
    new = _copy(model, f"coulomb_{site}")
    new.add_element(CoulombFriction(f"friction_{site}", e.a, e.b, T, extra=e.extra))
    unit = "N" if model.is_translational(e.a) else "N*m"
    free = [
        scaled_parameter(
            T.name,
            scale.load,
            "RMS load through the site",
            (0.2, 0.015, 1.0),
            unit,
            (),
            "dry-friction level, a fraction of the load the connection carries",
        )
    ]
    return new, free, {}


def _progressive(model, site, scale):
    e = model.elements[site]
    knee = sp.Symbol(f"knee_{site}", real=True)
    ratio = sp.Symbol(f"alpha_{site}", real=True)
    new = _copy(model, f"progressive_{site}")
    new.add_element(ProgressiveSpring(f"progressive_{site}", e.a, e.b, e.k, knee, ratio, e.extra))
    unit, display = ("m", ("mm", 1e3)) if model.is_translational(e.a) else ("rad", _DEG)
    # the knee at the median deflection, so that the record engages the second stage
    # half of the time: a knee only the record's peaks pass (0.4 x the peak deflection
    # is passed by 6 % of the tip-in record) leaves the stiffness ratio unidentifiable
    # and the cost a narrow well in the knee.  Beyond the peak a knee does nothing.  A
    # site that is still more than half of the record has no median: the RMS then.
    median = scale.median_deflection
    typical, what = (
        (median, "median deflection") if median > 0 else (scale.deflection, "RMS deflection")
    )
    reach = scale.peak_deflection / typical if typical > 0 else float("nan")
    kn = scaled_parameter(
        knee.name,
        typical,
        what,
        (1.0, 0.1, max(reach, 1.0)),
        unit,
        display,
        "knee of a second stage, passed by half of the record; at most its peak deflection",
    )
    al = FreeParameter(
        ratio.name, 2.0, 0.3, 8.0, "1", (), "second-stage/first-stage stiffness ratio 1-5 (ours)"
    )
    return new, [kn, al], {}


def _cubic(model, site, scale):
    e = model.elements[site]
    k3 = sp.Symbol(f"k3_{site}", real=True)
    new = _copy(model, f"cubic_{site}")
    new.add_element(PolynomialSpring(f"cubic_{site}", e.a, e.b, {3: k3}, extra=e.extra))
    unit = "N/m^3" if model.is_translational(e.a) else "N*m/rad^3"
    # k3 delta_peak^3 as a multiple of the linear force k delta_peak at the peak
    # deflection: 0.5 x nominal, 0.01 x (hardly harder) to 5 x (the knee spring's range)
    peak = scale.peak_deflection
    free = [
        scaled_parameter(
            k3.name,
            scale.stiffness / peak**2 if peak > 0 else float("nan"),
            "stiffness / peak deflection^2",
            (0.5, 0.01, 5.0),
            unit,
            (),
            "smooth hardening; at the peak deflection 0.01-5 x the linear force (ours)",
        )
    ]
    return new, free, {}


def _hooke(model, site, scale):
    e = model.elements[site]
    beta = sp.Symbol(f"beta_{site}", real=True)
    phase = sp.Symbol(f"phase_{site}", real=True)
    new = _copy(model, f"hooke_{site}")
    new.add_element(HookeJoint(f"hooke_{site}", e.a, e.b, e.k, e.c, beta, phase))
    free = [
        FreeParameter(
            beta.name,
            0.08,
            0.02,
            0.25,
            "rad",
            _DEG,
            "effective (uncancelled) joint angle 2-10 deg (ours; an angle: no scale)",
        ),
        FreeParameter(phase.name, 3.0, 0.3, 6.2, "rad", (), "yoke phase at t = 0, any"),
    ]
    return new, free, {}


def _mount(model, site, scale):
    inp = model.elements[site]
    new = _copy(model, "mount")
    Jh, km, cm = sp.symbols("J_housing k_mount c_mount", real=True)
    new.add_body("housing", label="powertrain housing", theta=Jh)
    new.add_mount("mounts", "housing", None, k=km, c=cm)
    Te = dynamicsymbols(inp.name, real=True)
    new.add_linear_force("reaction_" + site, on="housing", force=-Te)
    # the gearbox output turns relative to the housing: an element behind a gear ratio
    # deforms by an extra (1 - 1/i) theta_h (all axes parallel, transverse powertrain)
    for g in model.gear_constraints:
        for e in list(model.elements.values()):
            if isinstance(e, (Connection, Lash)) and e.a == g.driven:
                new.replace_element(_with_extra(e, [("housing", 1 - 1 / g.ratio)]))
        _turns_with_housing(new, g)
    # housing 60 x the inertia the input drives, mounts 60 x the stiffness of its shaft:
    # the housing's roll mode then sits at the driven body's own frequency scale
    # (10 Hz for the book's car, Kong et al.'s body vibration from the housing)
    J = 60.0 * scale.inertia
    free = [
        scaled_parameter(
            km.name,
            scale.stiffness,
            "stiffness of the shaft the input drives",
            (60.0, 10.0, 400.0),
            "N*m/rad",
            (),
            "powertrain roll stiffness of the mounts",
        ),
        scaled_parameter(
            cm.name,
            math.sqrt(60.0 * scale.stiffness * J),
            "damping scale sqrt(k_mount J_housing)",
            (0.158, 0.021, 1.58),
            "N*m*s/rad",
            (),
            "rubber mounts, damping ratio 0.01-0.8",
        ),
    ]
    return new, free, {Jh.name: J}


def _turns_with_housing(model, gear):
    """The driven body's inertia at its absolute speed ``w_driver / i + (1 - 1/i) w_h``.

    The model keeps the driven coordinate at ``theta_driver / i``; the kinetic
    energy of the rest, ``J (2 a w_driver w_h / i + a^2 w_h^2) / 2`` with
    ``a = 1 - 1/i``, enters as its two inertial torques (Lagrange).
    """
    t = dynamicsymbols._t
    a = 1 - 1 / gear.ratio
    J = next(iter(model.bodies[model.resolve_dof(gear.driven)[0]].inertia.values()))
    acc_h = sp.diff(model.coordinate("housing"), t, 2)
    acc_driven = sp.diff(model.coordinate(gear.driver), t, 2) / gear.ratio + a * acc_h
    model.add_linear_force(f"inertia_{gear.name}_driven", on=gear.driven, force=-J * a * acc_h)
    model.add_linear_force(f"inertia_{gear.name}_housing", on="housing", force=-J * a * acc_driven)


def _tire(model, site, scale):
    e = model.elements[site]
    body = e.b.partition(".")[0]
    new = _copy(model, "tire")
    Jw, kt, ct = sp.symbols("J_wheel k_tire c_tire", real=True)
    new.add_body("wheel", label="wheels", theta=Jw)
    new.remove_element(site)
    new.add_connection(site, e.a, "wheel", k=e.k, c=e.c, kind="shaft", extra=e.extra)
    new.add_connection("tire", "wheel", body, k=kt, c=ct, kind="tire")
    free = [
        scaled_parameter(
            kt.name,
            scale.stiffness,
            "series (shaft) stiffness",
            (5.0, 1.0, 27.0),
            "N*m/rad",
            (),
            "torsional sidewall stiffness of the driven tyres",
        ),
        scaled_parameter(
            ct.name,
            math.sqrt(5.0 * scale.stiffness * scale.inertia),
            "damping scale sqrt(k_tire J_vehicle)",
            (0.46, 0.062, 2.5),
            "N*m*s/rad",
            (),
            "longitudinal slip C_x r^2 / v",
        ),
    ]
    # the wheels 2.2 % of the vehicle's wheel-referred inertia (3 kg m^2 of a 1500 kg car)
    return new, free, {Jw.name: 0.0216 * scale.inertia}


def _stick_slip(model, site, scale):
    e = model.elements[site]
    signal = ["F_c"]
    kap, rs = sp.symbols(f"kappa_{site} rs_{site}", real=True)
    new = _copy(model, f"stickslip_{site}")
    new.replace_element(StickSlipClutch(site, e.a, e.b, e.k, e.c, signal[0], kap, rs))
    force = scale.signal(signal[0])
    free = [
        scaled_parameter(
            kap.name,
            scale.load / force if force > 0 else float("nan"),
            f"RMS load per unit {signal[0]}",
            (2.0, 0.6, 7.0),
            "m",
            (),
            "mu_k N_s R_m: the clutch holds about twice the RMS torque at the median clamp "
            "force (Crowther et al. 2004 Table 4 orders of magnitude)",
        ),
        FreeParameter(rs.name, 1.2, 1.0, 2.0, "1", (), "mu_s/mu_k 1.0-1.5 for organic facings"),
    ]
    return new, free, {}


def _with_extra(element, terms):
    """A copy of a connection or lash whose deformation gains ``terms``."""
    new = copy.copy(element)
    new.extra = tuple(element.extra) + tuple((p, sp.sympify(c, strict=True)) for p, c in terms)
    return new


EFFECTS = {}
for _eff in [
    Effect(
        "none",
        "no missing effect (null hypothesis)",
        "a residual consistent with measurement noise",
        _none_sites,
        _none,
    ),
    Effect(
        "gear_lash",
        "gear lash (backlash) in a shaft or mesh",
        "residual bursts right after the transmitted torque changes sign (clunk/shunt); "
        "restoring force flat in a band around zero twist",
        lambda m: _rot_connections(m, ("shaft", "mesh")),
        _lash,
    ),
    Effect(
        "clutch_stick_slip",
        "clutch stick-slip (limited, speed-dependent capacity)",
        "engine and gearbox speeds separate when the transmitted torque exceeds the clamp "
        "capacity; residual jumps where the relative speed leaves zero",
        _clutch_sites,
        _stick_slip,
        signals=("F_c",),
    ),
    Effect(
        "coulomb_friction",
        "Coulomb (dry) friction across a connection",
        "residual steps at every reversal of the relative speed; a jump at zero slip speed "
        "in the restoring-force view",
        _connections(("shaft", "spring", "mount", "damper"), False),
        _coulomb,
    ),
    Effect(
        "engine_mount_compliance",
        "powertrain housing on mounts instead of grounded",
        "an extra mode near the housing roll frequency (about 10 Hz) in the residual "
        "spectrum, excited by torque changes",
        _mount_sites,
        _mount,
    ),
    Effect(
        "tire_compliance",
        "tyre torsional compliance and longitudinal slip",
        "the shuffle frequency and damping are off: a residual at the first driveline mode, "
        "phase drifting through the record",
        _tire_sites,
        _tire,
    ),
    Effect(
        "hooke_joint",
        "second-order excitation of an angled propeller shaft",
        "a residual line at twice the shaft rotation frequency, moving with speed",
        lambda m: _rot_connections(m, ("shaft",)),
        _hooke,
    ),
    Effect(
        "nonlinear_stiffness",
        "progressive (hardening) stiffness",
        "residual grows with the square of the deflection; curvature in the restoring-force view",
        _connections(("shaft", "spring", "mount", "clutch")),
        _progressive,
    ),
    Effect(
        "cubic_stiffness",
        "smooth cubic hardening stiffness",
        "residual grows with the cube of the deflection, with no knee: smooth curvature "
        "in the restoring-force view (the smooth alternative to nonlinear_stiffness)",
        _connections(("shaft", "spring", "mount", "clutch")),
        _cubic,
    ),
]:
    EFFECTS[_eff.name] = _eff
