"""An independent reference simulator for synthetic truth: hidden laws, located events.

Synthetic records that test a fit or a diagnosis must not come from the code
under test.  This module simulates a model from the physical laws on a path of
its own: it takes only the *linear* part of a model from
:class:`nvhlib.linear.system.LinearSystem` (``M, C, K, B0, B1`` and the
deformation levers of its connections, whose derivation is checked
Newton-Euler against Lagrange), adds its *own* description of the hidden
nonlinear laws (one small dataclass per law, below) and integrates

.. math::

    M\\ddot q + C\\dot q + Kq + \\sum_j g_j\\,\\phi_j(\\delta_j, \\dot\\delta_j, z_j, t)
    = B_0 u + B_1\\dot u, \\qquad \\delta_j = g_j^T q + h_j^T u,

in absolute coordinates with :func:`scipy.integrate.solve_ivp` (Radau with an
analytic Jacobian by default).  Every law is smooth inside each of its modes;
every switching surface is an event located by ``solve_ivp`` and then
verified: the switching function is zero there to a tolerance, it had the
opposite sign just before, and at every output sample each law is checked to
be in the region its mode allows (a missed event raises).  No code is shared
with :mod:`nvhlib.nonlinear` or :mod:`nvhlib.identification.effects`.

Hidden laws (``site``: a connection name, a pair of DOFs ``(a, b)`` as names
or indices with ``b=None`` for ground, or a lever vector :math:`g`)

:class:`GearLash`
    dead band of total width :math:`b` in series with the connection's
    stiffness (which it replaces); contact damping that never pulls
    (``clip=True``: the contact force is :math:`\\max(0, k(\\delta - b/2) +
    c\\dot\\delta)`, separation where it reaches zero, as Modelica's
    ``ElastoBacklash`` intends) or that may pull (``clip=False``).
:class:`CoulombFriction`
    dry friction in parallel: true stick (``law="stick"``: the relative
    motion is a constraint while the force it needs stays below the static
    level) or ``law="tanh"``, :math:`F_c\\tanh(\\dot\\delta/v_s)`, a smooth
    law of a different form.
:class:`KneeSpring`
    extra stiffness :math:`\\alpha k` beyond a knee deflection (progressive
    spring, bump stop).
:class:`CubicSpring`
    smooth hardening :math:`k_3\\delta^3` in parallel.
:class:`StickSlipClutch`
    the connection's spring and damper in series with a friction interface
    of capacity :math:`\\kappa F(t)` (a measured clamp force, or a constant),
    static capacity :math:`r_s\\kappa F`; the slip angle is a state.
:class:`TyreCompliance`
    a linear change of the model itself: the connection is split by a wheel
    inertia and a tyre spring-damper, built with :class:`nvhlib.core.model.Model`.
:class:`EngineMount`
    a linear change too: the grounded powertrain housing becomes a body on
    mounts that takes the input torque's reaction, and every gear turns in
    it (the housing kinematics are derived in the class's docstring).
:class:`HookeJoint`
    the twist :math:`\\tfrac{\\beta^2}{4}\\sin(2\\theta_1 + \\varphi)` of an
    angled Cardan joint, acting through the shaft's stiffness and damping,
    with :math:`\\theta_1` the absolute rotation of the shaft's driving end
    (smooth; it is part of the static balance of the start).

The record starts at an absolute operating point (:func:`operating_point`):
given the initial inputs and the measured initial speeds, the rigid-body
motion, its acceleration and the static deflections are solved *with* the
nonlinear elements (lash closed on the loaded flank, springs pre-deflected,
clutch stuck carrying its torque, dry friction stuck or sliding as the
motion requires).  A record may instead start at rest deflections
(``start="rest"``) with a declared settling window.

:func:`scenario_record` makes a labelled synthetic
:class:`~nvhlib.identification.measurement.Measurement` of one of the book's
scenarios from a list of hidden laws and an initial load.
"""

import math
from bisect import bisect_right
from dataclasses import asdict, dataclass, field

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import root
from sympy.physics.mechanics import dynamicsymbols

from nvhlib.core.elements import Connection, GearConstraint, Input
from nvhlib.core.model import Model
from nvhlib.identification.measurement import Measurement
from nvhlib.linear.system import LinearSystem

__all__ = [
    "GearLash",
    "CoulombFriction",
    "KneeSpring",
    "CubicSpring",
    "StickSlipClutch",
    "TyreCompliance",
    "EngineMount",
    "HookeJoint",
    "OperatingPoint",
    "ReferenceSimulation",
    "ReferenceError",
    "truth_model",
    "operating_point",
    "simulate_reference",
    "scenario_record",
]


class ReferenceError(ValueError):
    """The reference simulator cannot run a case; the message names the element or value."""


# -- the hidden laws -------------------------------------------------------------------


@dataclass(frozen=True)
class GearLash:
    """Gear lash (backlash): a dead band in series with a connection.

    Parameters
    ----------
    site : str or tuple or array_like
        A connection of the model (replaced: its stiffness and damping act
        only in contact), a pair of DOFs ``(a, b)`` or a lever vector.
    gap : float
        Total lash :math:`b` [rad or m], > 0; contact at :math:`|\\delta| = b/2`.
    stiffness : float, optional
        Contact stiffness [N m/rad or N/m]; default the connection's.
    damping : float, optional
        Contact damping [N m s/rad or N s/m]; default the connection's.
    clip : bool
        The contact force never pulls (default True).
    """

    site: object
    gap: float
    stiffness: float = None
    damping: float = None
    clip: bool = True


@dataclass(frozen=True)
class CoulombFriction:
    """Dry friction across a site, in parallel with what is there.

    Parameters
    ----------
    site : str or tuple or array_like
        A connection, a pair of DOFs or a lever vector.
    level : float
        Sliding (Coulomb) friction :math:`F_c` [N m or N], > 0.
    static : float, optional
        Static level (breakaway) [N m or N], >= ``level``; default ``level``.
    law : {"stick", "tanh"}
        True stick, or the smooth :math:`F_c\\tanh(\\dot\\delta/v_s)`.
    v_scale : float, optional
        :math:`v_s` of the tanh law [rad/s or m/s] (required for it).
    """

    site: object
    level: float
    static: float = None
    law: str = "stick"
    v_scale: float = None


@dataclass(frozen=True)
class KneeSpring:
    """Progressive spring: extra stiffness beyond a knee deflection.

    Parameters
    ----------
    site : str or tuple or array_like
        A connection, a pair of DOFs or a lever vector.
    knee : float
        Knee deflection :math:`\\delta_0` [rad or m], > 0.
    ratio : float
        Added stiffness as a multiple :math:`\\alpha` of ``stiffness`` [1], > 0.
    stiffness : float, optional
        Reference stiffness :math:`k` [N m/rad or N/m]; default the connection's.
    knee_negative : float, optional
        Knee on the negative side [rad or m] (default ``knee``).
    """

    site: object
    knee: float
    ratio: float
    stiffness: float = None
    knee_negative: float = None


@dataclass(frozen=True)
class CubicSpring:
    """Smooth cubic hardening in parallel: :math:`\\phi = k_3\\delta^3`.

    Parameters
    ----------
    site : str or tuple or array_like
        A connection, a pair of DOFs or a lever vector.
    coefficient : float
        :math:`k_3` [N m/rad^3 or N/m^3], > 0.
    """

    site: object
    coefficient: float


@dataclass(frozen=True)
class StickSlipClutch:
    """A clutch that sticks and slips: compliance in series with a friction interface.

    Stuck, :math:`\\phi = k(\\delta - s) + c\\dot\\delta` with the slip angle
    :math:`s` constant; it breaks away when :math:`|\\phi|` reaches
    :math:`r_s\\kappa F(t)` and then carries :math:`\\pm\\kappa F(t)` while
    :math:`\\dot s = \\dot\\delta + (k(\\delta - s) \\mp \\kappa F)/c`; it sticks
    again when :math:`\\dot s` returns to zero.

    Parameters
    ----------
    site : str or tuple or array_like
        The clutch connection (replaced), a pair of DOFs or a lever vector.
    capacity : float
        :math:`\\kappa` [m] (torque per newton of ``signal``) or, without a
        signal, the kinetic capacity itself [N m].
    static_ratio : float
        :math:`r_s \\ge 1` [1].
    signal : str, optional
        Name of the clamp-force signal [N].
    stiffness, damping : float, optional
        :math:`k` and :math:`c > 0` (default the connection's).
    """

    site: object
    capacity: float
    static_ratio: float = 1.0
    signal: str = None
    stiffness: float = None
    damping: float = None


@dataclass(frozen=True)
class TyreCompliance:
    """Tyre torsional compliance: the connection split by a wheel inertia and a tyre.

    ``a --site (k, c)-- b`` becomes ``a --site (k, c)-- wheel --tyre (k_t, c_t)-- b``
    (a body ``"wheel"``, so that a wheel-speed sensor reads it, and symbols
    ``J_ref_wheel``, ``k_ref_tyre``, ``c_ref_tyre``).

    Parameters
    ----------
    site : str
        A connection of the model.
    inertia : float
        Wheel inertia [kg m^2 or kg], > 0.
    stiffness : float
        Tyre stiffness :math:`k_t` [N m/rad or N/m], > 0.
    damping : float
        Tyre damping :math:`c_t` [N m s/rad or N s/m], >= 0.
    """

    site: str
    inertia: float
    stiffness: float
    damping: float


@dataclass(frozen=True)
class EngineMount:
    """Powertrain housing on mounts: the grounded housing becomes a body.

    The housing (a body ``"housing"`` of inertia :math:`J_h`, symbols
    ``J_ref_housing``, ``k_ref_mount``, ``c_ref_mount``) rolls by
    :math:`\\theta_h` on mounts of stiffness :math:`k_m` and damping
    :math:`c_m` to ground, and carries the reaction :math:`-T` of the input
    torque :math:`T` (the site), which acts between the housing and the body
    it drives.  Every rigid gear pair of the model (ratio :math:`i =
    \\omega_1/\\omega_2` of driver 1 and driven 2) turns in the housing:
    its teeth impose the ratio on the rotations *relative to the housing*,

    .. math::

        \\theta_1 - \\theta_h = i\\,(\\theta_2 - \\theta_h)
        \\quad\\Longrightarrow\\quad
        \\theta_2 = \\frac{\\theta_1}{i} + \\Bigl(1 - \\frac1i\\Bigr)\\theta_h ,

    so that the model's coordinate :math:`\\theta_1/i` of the driven body
    misses :math:`a\\theta_h`, :math:`a = 1 - 1/i`.  The reference puts that
    term where it acts: every connection at the driven body deforms by
    :math:`\\pm a\\theta_h` more (its lever on :math:`\\theta_h` is the gear
    reaction on the housing), and the driven body's inertia :math:`J_2`
    turns at the absolute speed :math:`\\dot\\theta_1/i + a\\dot\\theta_h`:
    beyond the :math:`\\tfrac12 J_2(\\dot\\theta_1/i)^2` the model already
    has, its kinetic energy adds
    :math:`\\tfrac12 J_2\\,(2a\\dot\\theta_1\\dot\\theta_h/i + a^2\\dot\\theta_h^2)`,
    whose Lagrange terms are the inertial torques
    :math:`-J_2 a\\ddot\\theta_h` on the driven body and
    :math:`-J_2 a(\\ddot\\theta_1/i + a\\ddot\\theta_h)` on the housing
    (two linear forces of the truth model).  The housing's free body then reads

    .. math::

        J_h\\ddot\\theta_h + J_2 a\\,(\\ddot\\theta_1/i + a\\ddot\\theta_h)
        + c_m\\dot\\theta_h + k_m\\theta_h = -T - a\\,T_2 ,

    with :math:`T_2` the torque the driven side's connections transmit.  At
    rest with the driven side held, :math:`T_2 = iT` and the housing rolls
    back by :math:`\\theta_h = -iT/k_m`: the mounts carry the whole output
    torque (:math:`-T/k_m` without a gear).

    Parameters
    ----------
    site : str
        A torque input of the model on a rotational body (its reaction goes
        to the housing).
    inertia : float
        Housing roll inertia :math:`J_h` [kg m^2], > 0.
    stiffness : float
        Mount roll stiffness :math:`k_m` [N m/rad], > 0.
    damping : float
        Mount roll damping :math:`c_m` [N m s/rad], >= 0.
    """

    site: str
    inertia: float
    stiffness: float
    damping: float


@dataclass(frozen=True)
class HookeJoint:
    """Second-order twist of an angled Cardan (Hooke) joint at a shaft.

    The joint turns the shaft's driving end by
    :math:`e(\\theta_1) = \\tfrac{\\beta^2}{4}\\sin(2\\theta_1 + \\varphi)`, a
    known function of the *absolute* rotation :math:`\\theta_1` of the
    shaft's port ``a``; the shaft's stiffness :math:`k` and damping
    :math:`c` then carry the extra force

    .. math::

        \\phi = -\\Bigl(k e + c\\dot e\\Bigr), \\qquad
        \\dot e = \\frac{\\beta^2}{2}\\cos(2\\theta_1 + \\varphi)\\,\\dot\\theta_1,

    along the shaft's lever (a forcing at twice the shaft speed).  The moment
    :math:`\\phi\\,\\partial e/\\partial\\theta_1` on the input yoke is of
    order :math:`\\beta^2` smaller and left out.  Smooth: no events.

    Parameters
    ----------
    site : str
        A connection between two rotations (the propeller shaft; kept).
    angle : float
        Effective joint angle :math:`\\beta` [rad], > 0.
    phase : float
        Yoke phase :math:`\\varphi` at zero rotation [rad].
    stiffness, damping : float, optional
        :math:`k` [N m/rad] and :math:`c` [N m s/rad]; default the connection's.
    """

    site: str
    angle: float
    phase: float = 0.0
    stiffness: float = None
    damping: float = None


_LAWS = (
    GearLash,
    CoulombFriction,
    KneeSpring,
    CubicSpring,
    StickSlipClutch,
    TyreCompliance,
    EngineMount,
    HookeJoint,
)
_LINEAR_CHANGES = (TyreCompliance, EngineMount)


# -- results --------------------------------------------------------------------------


@dataclass(frozen=True)
class OperatingPoint:
    """The absolute state a record starts from.

    Attributes
    ----------
    q : ndarray, shape (n,)
        Positions [rad or m] (static deflections plus the rigid-body gauge).
    v : ndarray, shape (n,)
        Velocities [rad/s or m/s] (rigid-body motion at the measured speed).
    z : ndarray, shape (nz,)
        Internal states (slip angle of each clutch) [rad or m].
    rigid_acceleration : ndarray, shape (n,)
        Acceleration of the rigid-body motion [rad/s^2 or m/s^2].
    modes : tuple of str
        Mode of every hidden law.
    forces : dict of str to float
        Force or torque each hidden law carries [N or N m].
    residual : float
        Largest equation-of-motion residual at the start, relative to the
        largest generalised force [1].
    start : str
        ``"steady"`` or ``"rest"``.
    """

    q: np.ndarray
    v: np.ndarray
    z: np.ndarray
    rigid_acceleration: np.ndarray
    modes: tuple
    forces: dict
    residual: float
    start: str


@dataclass(frozen=True)
class ReferenceSimulation:
    """A simulation of the reference simulator.

    Attributes
    ----------
    time : ndarray, shape (N,)
        Sample times [s].
    q, v, a : ndarray, shape (N, n)
        Positions, velocities and accelerations of the DOFs [SI].
    z : ndarray, shape (N, nz)
        Internal states.
    outputs : dict of str to ndarray, shape (N,)
        The requested outputs [SI].
    events : list of tuple
        ``(time, law index, from mode, to mode)`` of every located switch.
    dof_names : list of str
        Names of the DOFs.
    start : OperatingPoint
        Where it started.
    solver : dict
        Integrator, tolerances and checks.
    """

    time: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    z: np.ndarray
    outputs: dict
    events: list
    dof_names: list
    start: OperatingPoint
    solver: dict = field(default_factory=dict)


# -- building the truth model --------------------------------------------------------


def truth_model(model, values, hidden=()):
    """Apply the linear changes (:class:`TyreCompliance`, :class:`EngineMount`) of a truth.

    The new model is built with :class:`nvhlib.core.model.Model` directly;
    the original is not modified.

    Parameters
    ----------
    model : nvhlib.core.model.Model
        The model.
    values : dict of str to float
        A value for every symbol of ``model`` [SI].
    hidden : sequence
        Hidden laws; only :class:`TyreCompliance` and :class:`EngineMount`
        change the model.

    Returns
    -------
    model : nvhlib.core.model.Model
        The truth model (``model`` itself if nothing changes it).
    values : dict of str to float
        Values of its symbols [SI].

    Raises
    ------
    ReferenceError
        For a tyre site that is not a connection between two bodies, a mount
        site that is not a torque input on a rotation, or a gear train the
        housing kinematics does not cover.

    Examples
    --------
    >>> from nvhlib.identification.scenarios import tipin_model
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> sc = get_scenario("tipin_shuffle")
    >>> tyre = TyreCompliance("driveshaft", inertia=3.0, stiffness=8e4, damping=1500.0)
    >>> m, vals = truth_model(tipin_model(), sc.values, [tyre])
    >>> m.dof_names
    ['engine.theta', 'gearbox.theta', 'final.theta', 'vehicle.theta', 'wheel.theta']
    """
    values = dict(values)
    for law in hidden:
        if not isinstance(law, _LAWS):
            raise ReferenceError(f"hidden law {law!r} is not one of {[c.__name__ for c in _LAWS]}")
        if isinstance(law, TyreCompliance):
            model, values = _split_with_tyre(model, values, law)
        elif isinstance(law, EngineMount):
            model, values = _mount_housing(model, values, law)
    return model, values


def _split_with_tyre(model, values, law):
    site = model.elements.get(law.site)
    if not isinstance(site, Connection) or site.b is None or isinstance(site.a, tuple):
        raise ReferenceError(
            f"TyreCompliance: site {law.site!r} must be a connection between two bodies of "
            f"model {model.name!r}"
        )
    _check_added_body(model, law, "wheel", "tyre")
    new = model.copy(f"{model.name}__ref_tyre")
    new.remove_element(law.site)
    body = site.b.partition(".")[0]
    dof = next(iter(model.bodies[body].coordinates))
    Jw, kt, ct = new.parameters("J_ref_wheel k_ref_tyre c_ref_tyre")
    new.add_body("wheel", label="wheels (reference truth)", **{dof: Jw})
    new.add_connection(law.site, site.a, "wheel", k=site.k, c=site.c, kind=site.kind)
    new.add_connection("tyre", "wheel", site.b, k=kt, c=ct, kind="tire")
    values.update({"J_ref_wheel": law.inertia, "k_ref_tyre": law.stiffness})
    values["c_ref_tyre"] = law.damping
    return new, values


def _check_added_body(model, law, body, element):
    """Refuse a bad added body (inertia, stiffness, damping) or a name the model has."""
    what = type(law).__name__
    _positive(law.inertia, f"{what}.inertia")
    _positive(law.stiffness, f"{what}.stiffness")
    if not law.damping >= 0:
        raise ReferenceError(f"{what}.damping must be >= 0, got {law.damping!r}")
    if body in model.bodies or element in model.elements:
        raise ReferenceError(
            f"{what}: model {model.name!r} already has a body {body!r} or an element {element!r}"
        )


def _mount_housing(model, values, law):
    """The model with its housing on mounts (see :class:`EngineMount`)."""
    inp = model.elements.get(law.site)
    body = inp.on.partition(".")[0] if isinstance(inp, Input) and isinstance(inp.on, str) else None
    if body not in model.bodies or "theta" not in model.bodies[body].coordinates:
        raise ReferenceError(
            f"EngineMount: site {law.site!r} must be a torque input on a rotational body of "
            f"model {model.name!r}"
        )
    _check_added_body(model, law, "housing", "mounts")
    gears = {model.resolve_dof(g.driven)[0]: g for g in model.gear_constraints}
    for g in gears.values():
        if model.resolve_dof(g.driver)[0] in gears:
            raise ReferenceError(
                f"EngineMount: gear {g.name!r} is driven through another gear; the housing "
                "kinematics of a gear chain is not written"
            )
    new = Model(f"{model.name}__ref_mount", model.description)
    new.bodies = dict(model.bodies)
    new.parameter_kinds = dict(model.parameter_kinds)
    Jh, km, cm = new.parameters("J_ref_housing k_ref_mount c_ref_mount")
    new.add_body("housing", label="powertrain housing (reference truth)", theta=Jh)
    for name, e in model.elements.items():
        new.elements[name] = e if isinstance(e, GearConstraint) else _moved(e, gears)
    new.add_mount("mounts", "housing", None, k=km, c=cm)
    new.add_linear_force(f"reaction_{law.site}", "housing", -inp.symbol)
    t = dynamicsymbols._t
    housing = new.coordinate("housing")
    for driven, g in gears.items():
        a = 1 - 1 / g.ratio
        J2 = next(iter(model.bodies[driven].inertia.values()))
        absolute = sp.diff(new.coordinate(g.driver), t, 2) / g.ratio + a * sp.diff(housing, t, 2)
        new.add_linear_force(f"inertia_{driven}_housing", driven, -J2 * a * sp.diff(housing, t, 2))
        new.add_linear_force(f"inertia_housing_{driven}", "housing", -J2 * a * absolute)
    values.update({"J_ref_housing": law.inertia, "k_ref_mount": law.stiffness})
    values["c_ref_mount"] = law.damping
    return new, values


def _moved(element, gears):
    """An element at a gear-driven body with its deformation relative to the housing."""
    touched = [p for p in element.ports() if isinstance(p, str) and p.partition(".")[0] in gears]
    if not touched:
        return element
    ends = [
        (end, sign)
        for end, sign in ((element.a, 1), (element.b, -1))
        if isinstance(end, str) and end.partition(".")[0] in gears
    ]
    if not isinstance(element, Connection) or len(ends) != len(touched):
        raise ReferenceError(
            f"EngineMount: element {element.name!r} acts on a gear-driven body other than by "
            "a plain end of a connection; its housing term is not written"
        )
    terms = list(element.extra)
    for end, sign in ends:
        terms.append(("housing", sign * (1 - 1 / gears[end.partition(".")[0]].ratio)))
    e = element
    return Connection(e.name, e.a, e.b, e.k, e.c, e.kind, terms)


# -- resolved laws (numbers on levers) ------------------------------------------------


class _Law:
    """A hidden law resolved on a lever: numbers only."""

    state = 0  # internal states it adds
    constraint = False

    def __init__(self, spec, g, h, name):
        self.spec, self.g, self.h, self.name = spec, g, h, name
        self.sense = g  # the lever of what the law reads (its deformation, unless it says)

    def delta(self, q, v, u, ud):
        return self.g @ q + self.h @ u, self.g @ v + self.h @ ud

    def stiffness(self):
        """Restoring stiffness when engaged (for rigid-body modes and scales)."""
        return 0.0

    def static_load(self, q, v0, u0, eps):
        """Force at the static state ``(q, v0)`` and its gradient by ``q``."""
        f, kd = self.static_force(self.g @ q + self.h @ u0, eps)
        return f, kd * self.g


class _Lash(_Law):
    modes = ("free", "contact+", "contact-")

    def __init__(self, spec, g, h, name, k, c):
        super().__init__(spec, g, h, name)
        _positive(spec.gap, f"{name}: gap")
        self.half, self.k, self.c, self.clip = spec.gap / 2.0, k, c, spec.clip

    def stiffness(self):
        return self.k

    def force(self, mode, d, dd, z, t, sig):
        if mode == "contact+":
            return self.k * (d - self.half) + self.c * dd, self.k, self.c
        if mode == "contact-":
            return self.k * (d + self.half) + self.c * dd, self.k, self.c
        return 0.0, 0.0, 0.0

    def static_force(self, d, eps):
        if d > self.half:
            return self.k * (d - self.half) + eps * self.k * self.half, self.k
        if d < -self.half:
            return self.k * (d + self.half) - eps * self.k * self.half, self.k
        return eps * self.k * d, eps * self.k

    def events(self, mode):
        r = self.c / self.k
        if mode == "contact+":
            if self.clip:
                return [("release", lambda d, dd, z, t, s: (d - self.half) + r * dd, -1)]
            return [("release", lambda d, dd, z, t, s: d - self.half, -1)]
        if mode == "contact-":
            if self.clip:
                return [("release", lambda d, dd, z, t, s: (d + self.half) + r * dd, 1)]
            return [("release", lambda d, dd, z, t, s: d + self.half, 1)]
        if self.clip:
            plus = lambda d, dd, z, t, s: min(d - self.half, d - self.half + r * dd)  # noqa: E731
            minus = lambda d, dd, z, t, s: max(d + self.half, d + self.half + r * dd)  # noqa: E731
        else:
            plus = lambda d, dd, z, t, s: d - self.half  # noqa: E731
            minus = lambda d, dd, z, t, s: d + self.half  # noqa: E731
        return [("contact+", plus, 1), ("contact-", minus, -1)]

    def switch(self, mode, label, d, dd, z, t, sig):
        return "free" if label == "release" else label

    def mode_at(self, d, dd):
        r = self.c / self.k if self.clip else 0.0
        if d > self.half and (d - self.half) + r * dd > 0:
            return "contact+"
        if d < -self.half and (d + self.half) + r * dd < 0:
            return "contact-"
        return "free"

    def violation(self, mode, d, dd, z, t, sig, tol):
        """Positive if the state lies outside the region of ``mode`` by more than ``tol``."""
        scale = self.half
        r = self.c / self.k if self.clip else 0.0
        if mode == "contact+":
            return -((d - self.half) + r * dd) / scale - tol
        if mode == "contact-":
            return ((d + self.half) + r * dd) / scale - tol
        plus = min(d - self.half, d - self.half + r * dd)
        minus = max(d + self.half, d + self.half + r * dd)
        return max(plus, -minus) / scale - tol


class _Knee(_Law):
    modes = ("inside", "above", "below")

    def __init__(self, spec, g, h, name, k):
        super().__init__(spec, g, h, name)
        _positive(spec.knee, f"{name}: knee")
        _positive(spec.ratio, f"{name}: ratio")
        self.up = spec.knee
        self.down = spec.knee if spec.knee_negative is None else spec.knee_negative
        _positive(self.down, f"{name}: knee_negative")
        self.ka = spec.ratio * k

    def force(self, mode, d, dd, z, t, sig):
        if mode == "above":
            return self.ka * (d - self.up), self.ka, 0.0
        if mode == "below":
            return self.ka * (d + self.down), self.ka, 0.0
        return 0.0, 0.0, 0.0

    def static_force(self, d, eps):
        mode = self.mode_at(d, 0.0)
        f, kd, _ = self.force(mode, d, 0.0, None, 0.0, None)
        return f, kd

    def events(self, mode):
        if mode == "above":
            return [("inside", lambda d, dd, z, t, s: d - self.up, -1)]
        if mode == "below":
            return [("inside", lambda d, dd, z, t, s: d + self.down, 1)]
        return [
            ("above", lambda d, dd, z, t, s: d - self.up, 1),
            ("below", lambda d, dd, z, t, s: d + self.down, -1),
        ]

    def switch(self, mode, label, d, dd, z, t, sig):
        return label

    def mode_at(self, d, dd):
        return "above" if d > self.up else "below" if d < -self.down else "inside"

    def violation(self, mode, d, dd, z, t, sig, tol):
        s = self.up
        if mode == "above":
            return (self.up - d) / s - tol
        if mode == "below":
            return (d + self.down) / s - tol
        return max(d - self.up, -self.down - d) / s - tol


class _Cubic(_Law):
    modes = ("smooth",)

    def __init__(self, spec, g, h, name):
        super().__init__(spec, g, h, name)
        _positive(spec.coefficient, f"{name}: coefficient")
        self.k3 = spec.coefficient

    def force(self, mode, d, dd, z, t, sig):
        return self.k3 * d**3, 3.0 * self.k3 * d**2, 0.0

    def static_force(self, d, eps):
        return self.k3 * d**3, 3.0 * self.k3 * d**2

    def events(self, mode):
        return []

    def mode_at(self, d, dd):
        return "smooth"

    def violation(self, *args):
        return -1.0


class _Hooke(_Law):
    """The twist of a Cardan joint: it reads the absolute rotation of the input yoke."""

    modes = ("smooth",)

    def __init__(self, spec, g, h, name, k, c, yoke):
        super().__init__(spec, g, h, name)
        _positive(spec.angle, f"{name}: angle")
        if not (isinstance(spec.phase, (int, float, np.floating)) and math.isfinite(spec.phase)):
            raise ReferenceError(f"{name}: phase must be a finite number, got {spec.phase!r}")
        _positive(k, f"{name}: stiffness")
        self.k, self.c, self.b2, self.phase = k, c or 0.0, spec.angle**2, float(spec.phase)
        self.sense = yoke

    def delta(self, q, v, u, ud):
        return self.sense @ q, self.sense @ v  # input yoke: absolute angle and speed

    def force(self, mode, theta, omega, z, t, sig):
        arg = 2.0 * theta + self.phase
        s, co = math.sin(arg), math.cos(arg)
        phi = -(self.k * self.b2 / 4.0 * s + self.c * self.b2 / 2.0 * co * omega)
        dtheta = -(self.k * self.b2 / 2.0 * co - self.c * self.b2 * s * omega)
        return phi, dtheta, -self.c * self.b2 / 2.0 * co

    def static_load(self, q, v0, u0, eps):
        phi, dtheta, _ = self.force("smooth", self.sense @ q, self.sense @ v0, 0.0, 0.0, None)
        return phi, dtheta * self.sense

    def events(self, mode):
        return []

    def mode_at(self, d, dd):
        return "smooth"

    def violation(self, *args):
        return -1.0


class _Friction(_Law):
    def __init__(self, spec, g, h, name):
        super().__init__(spec, g, h, name)
        _positive(spec.level, f"{name}: level")
        self.level = spec.level
        self.static_level = spec.level if spec.static is None else spec.static
        if self.static_level < self.level:
            raise ReferenceError(f"{name}: static level {self.static_level} < level {self.level}")
        if spec.law not in ("stick", "tanh"):
            raise ReferenceError(f"{name}: law {spec.law!r} must be 'stick' or 'tanh'")
        self.tanh = spec.law == "tanh"
        if self.tanh:
            _positive(spec.v_scale, f"{name}: v_scale (tanh law)")
            self.vs = spec.v_scale
        elif np.any(h != 0):
            raise ReferenceError(
                f"{name}: true stick across a prescribed motion input is not supported "
                "(use law='tanh')"
            )
        self.modes = ("smooth",) if self.tanh else ("stuck", "slip+", "slip-")

    def force(self, mode, d, dd, z, t, sig):
        if self.tanh:
            th = math.tanh(dd / self.vs)
            return self.level * th, 0.0, self.level * (1.0 - th * th) / self.vs
        if mode == "slip+":
            return self.level, 0.0, 0.0
        if mode == "slip-":
            return -self.level, 0.0, 0.0
        return 0.0, 0.0, 0.0  # stuck: a constraint, its force from the constraint solve

    def static_force(self, d, eps):
        return 0.0, 0.0

    def events(self, mode):
        if self.tanh:
            return []
        if mode == "slip+":
            return [("stop", lambda d, dd, z, t, s: dd, -1)]
        if mode == "slip-":
            return [("stop", lambda d, dd, z, t, s: dd, 1)]
        return []  # breakaway is checked on the constraint force (see _Engine)

    def mode_at(self, d, dd):
        if self.tanh:
            return "smooth"
        return "slip+" if dd > 0 else "slip-" if dd < 0 else "stuck"

    def violation(self, mode, d, dd, z, t, sig, tol, vscale=1.0):
        if mode == "slip+":
            return -dd / vscale - tol
        if mode == "slip-":
            return dd / vscale - tol
        return -1.0


class _Clutch(_Law):
    modes = ("stuck", "slip+", "slip-")
    state = 1

    def __init__(self, spec, g, h, name, k, c):
        super().__init__(spec, g, h, name)
        _positive(spec.capacity, f"{name}: capacity")
        _positive(k, f"{name}: stiffness")
        _positive(c, f"{name}: damping (a clutch in series with its damper needs c > 0)")
        if spec.static_ratio < 1:
            raise ReferenceError(f"{name}: static_ratio must be >= 1, got {spec.static_ratio}")
        self.k, self.c, self.rs, self.signal = k, c, spec.static_ratio, spec.signal

    def stiffness(self):
        return self.k

    def capacity(self, t, sig):
        return self.spec.capacity * (sig(self.signal, t) if self.signal else 1.0)

    def force(self, mode, d, dd, z, t, sig):
        if mode == "stuck":
            return self.k * (d - z) + self.c * dd, self.k, self.c
        cap = self.capacity(t, sig)
        return (cap if mode == "slip+" else -cap), 0.0, 0.0

    def dforce_dz(self, mode):
        return -self.k if mode == "stuck" else 0.0

    def zdot(self, mode, d, dd, z, t, sig):
        if mode == "stuck":
            return 0.0, 0.0, 0.0, 0.0
        phi = self.force(mode, d, dd, z, t, sig)[0]
        # ds/dt and its derivatives by d, dd, z
        return dd + (self.k * (d - z) - phi) / self.c, self.k / self.c, 1.0, -self.k / self.c

    def static_force(self, d, eps):
        return self.k * d, self.k

    def events(self, mode):
        if mode == "stuck":

            def slip(d, dd, z, t, s):
                return abs(self.k * (d - z) + self.c * dd) - self.rs * self.capacity(t, s)

            return [("slip", slip, 1)]
        sgn = 1.0 if mode == "slip+" else -1.0
        return [("stick", lambda d, dd, z, t, s: self.zdot(mode, d, dd, z, t, s)[0], -sgn)]

    def switch(self, mode, label, d, dd, z, t, sig):
        if label == "slip":
            return "slip+" if self.k * (d - z) + self.c * dd > 0 else "slip-"
        return "stuck"

    def mode_at(self, d, dd):
        return "stuck"

    def violation(self, mode, d, dd, z, t, sig, tol):
        cap = self.capacity(t, sig)
        if mode == "stuck":
            return (abs(self.k * (d - z) + self.c * dd) - self.rs * cap) / max(cap, 1e-300) - tol
        sgn = 1.0 if mode == "slip+" else -1.0
        return -sgn * self.zdot(mode, d, dd, z, t, sig)[0] / max(self.scale_v, 1e-300) - tol


# -- the engine -------------------------------------------------------------------------


class _Engine:
    """Linear matrices plus resolved laws; right-hand side, Jacobian, events."""

    def __init__(self, lin, hidden, time, inputs, signals):
        self.lin = lin
        self.n = lin.n
        self.M, self.C, self.K = lin.M.copy(), lin.C.copy(), lin.K.copy()
        self.B0, self.B1 = lin.B0.copy(), lin.B1.copy()
        self.input_names = list(lin.inputs)
        self.time = np.asarray(time, dtype=float)
        self.U = np.array([_signal_array(inputs, name, self.time) for name in self.input_names])
        self._times = self.time.tolist()  # bisect on floats: the solver asks u(t) per stage
        self.signals = {k: np.asarray(v, dtype=float) for k, v in (signals or {}).items()}
        self.laws, self.replaced = [], {}
        self.mounted = any(isinstance(spec, EngineMount) for spec in hidden)
        for spec in hidden:
            if isinstance(spec, _LINEAR_CHANGES):
                continue
            self.laws.append(self._resolve(spec, _law_name(spec)))
        self.Minv = np.linalg.inv(self.M)
        self.nz = sum(law.state for law in self.laws)
        self.zindex = {}
        j = 0
        for idx, law in enumerate(self.laws):
            if law.state:
                self.zindex[idx] = j
                j += law.state
        self._projectors = {}
        self._stuck = {}

    # inputs and signals: first-order hold between samples
    def u(self, t):
        if not self.input_names:
            return np.zeros(0), np.zeros(0)
        k = min(max(bisect_right(self._times, t) - 1, 0), len(self._times) - 2)
        t0, t1 = self.time[k], self.time[k + 1]
        slope = (self.U[:, k + 1] - self.U[:, k]) / (t1 - t0)
        return self.U[:, k] + slope * (t - t0), slope

    def sig(self, name, t):
        if name not in self.signals:
            raise ReferenceError(f"signal {name!r} not given (have {sorted(self.signals)})")
        return float(np.interp(t, self.time, self.signals[name]))

    def _resolve(self, spec, name):
        g, h, conn = _lever(self.lin, spec.site, name)
        k = c = 0.0
        if conn is not None:
            k, c = _connection_kc(self.lin, conn)
        if isinstance(spec, (GearLash, StickSlipClutch)):
            ks = k if spec.stiffness is None else spec.stiffness
            cs = c if spec.damping is None else spec.damping
            if conn is not None:
                if conn in self.replaced:
                    raise ReferenceError(f"{name}: connection {conn!r} is already replaced")
                self.replaced[conn] = name
                self._remove(g, h, k, c)
            elif spec.stiffness is None:
                raise ReferenceError(
                    f"{name}: give a stiffness for a site that is not a connection"
                )
            if isinstance(spec, GearLash):
                _positive(ks, f"{name}: contact stiffness")
                return _Lash(spec, g, h, name, ks, cs or 0.0)
            return _Clutch(spec, g, h, name, ks, cs)
        if isinstance(spec, KneeSpring):
            ks = k if spec.stiffness is None else spec.stiffness
            _positive(ks, f"{name}: reference stiffness")
            return _Knee(spec, g, h, name, ks)
        if isinstance(spec, CubicSpring):
            return _Cubic(spec, g, h, name)
        if isinstance(spec, HookeJoint):
            if conn is None:
                raise ReferenceError(f"{name}: the site must be a connection (the shaft)")
            ks = k if spec.stiffness is None else spec.stiffness
            cs = c if spec.damping is None else spec.damping
            yoke = _yoke_lever(self.lin, conn, name, self.mounted)
            return _Hooke(spec, g, h, name, ks, cs, yoke)
        if isinstance(spec, CoulombFriction):
            return _Friction(spec, g, h, name)
        raise ReferenceError(f"{name}: unknown law {spec!r}")

    def _remove(self, g, h, k, c):
        """Take a connection out of the linear part (a law replaces it)."""
        G = np.outer(g, g)
        self.K -= k * G
        self.C -= c * G
        self.B0 += k * np.outer(g, h)
        self.B1 += c * np.outer(g, h)

    def stuck_set(self, modes):
        key = tuple(modes)
        if key not in self._stuck:
            self._stuck[key] = tuple(
                i
                for i, (law, m) in enumerate(zip(self.laws, key, strict=True))
                if isinstance(law, _Friction) and m == "stuck"
            )
        return self._stuck[key]

    def projector(self, stuck):
        """``(Mc, L)``: accelerations ``a = Mc F`` and constraint forces ``phi = L F``."""
        if stuck not in self._projectors:
            if not stuck:
                self._projectors[stuck] = (self.Minv, np.zeros((0, self.n)))
            else:
                Gs = np.array([self.laws[i].g for i in stuck])
                S = Gs @ self.Minv @ Gs.T
                L = np.linalg.solve(S, Gs @ self.Minv)
                self._projectors[stuck] = (self.Minv - self.Minv @ Gs.T @ L, L)
        return self._projectors[stuck]

    def split(self, y):
        n = self.n
        return y[:n], y[n : 2 * n], y[2 * n :]

    def evaluate(self, t, y, modes, jacobian=False):
        """Accelerations, internal rates, constraint forces (and the Jacobian)."""
        q, v, z = self.split(y)
        u, ud = self.u(t)
        F = self.B0 @ u + self.B1 @ ud - self.K @ q - self.C @ v
        n = self.n
        zd = np.zeros(self.nz)
        if jacobian:  # the right-hand side alone is asked far more often
            dFdq, dFdv = -self.K, -self.C
            dFdz = np.zeros((n, self.nz))
            dzd = np.zeros((self.nz, 2 * n + self.nz))
        stuck = self.stuck_set(modes)
        for i, (law, mode) in enumerate(zip(self.laws, modes, strict=True)):
            if i in stuck:
                continue
            d, dd = law.delta(q, v, u, ud)
            zi = z[self.zindex[i]] if i in self.zindex else 0.0
            phi, kd, cd = law.force(mode, d, dd, zi, t, self.sig)
            F -= law.g * phi
            if jacobian:
                dFdq -= kd * np.outer(law.g, law.sense)
                dFdv -= cd * np.outer(law.g, law.sense)
            if i in self.zindex:
                j = self.zindex[i]
                if jacobian:
                    dFdz[:, j] -= law.g * law.dforce_dz(mode)
                rate, a_d, a_dd, a_z = law.zdot(mode, d, dd, zi, t, self.sig)
                zd[j] = rate
                if jacobian:
                    dzd[j, :n] = a_d * law.g
                    dzd[j, n : 2 * n] = a_dd * law.g
                    dzd[j, 2 * n + j] = a_z
        Mc, L = self.projector(stuck)
        a = Mc @ F
        lam = L @ F
        if not jacobian:
            return a, zd, lam
        J = np.zeros((2 * n + self.nz, 2 * n + self.nz))
        J[:n, n : 2 * n] = np.eye(n)
        J[n : 2 * n, :n] = Mc @ dFdq
        J[n : 2 * n, n : 2 * n] = Mc @ dFdv
        J[n : 2 * n, 2 * n :] = Mc @ dFdz
        J[2 * n :, :] = dzd
        return a, zd, lam, J

    def rhs(self, modes):
        n = self.n

        def fun(t, y):
            a, zd, _ = self.evaluate(t, y, modes)
            return np.concatenate([y[n : 2 * n], a, zd])

        def jac(t, y):
            return self.evaluate(t, y, modes, jacobian=True)[3]

        return fun, jac

    def event_functions(self, modes):
        """solve_ivp events for the current modes, each tagged ``(law, label)``."""
        out = []
        stuck = self.stuck_set(modes)
        for i, (law, mode) in enumerate(zip(self.laws, modes, strict=True)):
            for label, func, direction in law.events(mode):
                out.append(self._event(i, label, func, direction))
            if i in stuck:
                out.append(self._breakaway(i, modes, stuck))
        return out

    def _event(self, i, label, func, direction):
        law = self.laws[i]

        def ev(t, y):
            q, v, z = self.split(y)
            u, ud = self.u(t)
            d, dd = law.delta(q, v, u, ud)
            zi = z[self.zindex[i]] if i in self.zindex else 0.0
            return func(d, dd, zi, t, self.sig)

        ev.terminal, ev.direction, ev.tag = True, direction, (i, label)
        return ev

    def _breakaway(self, i, modes, stuck):
        law, k = self.laws[i], stuck.index(i)

        def ev(t, y):
            return abs(self.evaluate(t, y, modes)[2][k]) - law.static_level

        ev.terminal, ev.direction, ev.tag = True, 1, (i, "breakaway")
        return ev

    def constraint_forces(self, t, y, modes):
        stuck = self.stuck_set(modes)
        lam = self.evaluate(t, y, modes)[2]
        return dict(zip(stuck, lam, strict=True))

    def law_state(self, i, t, y):
        q, v, z = self.split(y)
        u, ud = self.u(t)
        d, dd = self.laws[i].delta(q, v, u, ud)
        zi = z[self.zindex[i]] if i in self.zindex else 0.0
        return d, dd, zi


# -- operating point ----------------------------------------------------------------------


def _rigid_modes(engine):
    Kt = engine.K.copy()
    for law in engine.laws:
        Kt += law.stiffness() * np.outer(law.g, law.g)
    scale = np.max(np.abs(Kt)) if np.any(Kt) else 1.0
    w, V = np.linalg.eigh(0.5 * (Kt + Kt.T))
    return V[:, np.abs(w) <= 1e-9 * scale], Kt


def operating_point(engine, speeds=None, start="steady", gauge=None):
    """Solve the absolute state a record starts from (see the module docstring).

    Parameters
    ----------
    engine : object
        The simulator's internal engine (built by :func:`simulate_reference`).
    speeds : dict of int to float, optional
        Measured initial speed of some DOFs (index -> rad/s or m/s); they set
        the rigid-body motion.
    start : {"steady", "rest"}
        Steady state with the nonlinear elements, or zero deflections.
    gauge : ndarray, shape (n,), optional
        Positions whose rigid-body part the start keeps (default zero).

    Returns
    -------
    OperatingPoint
        Positions, velocities, modes and forces at the start.

    Raises
    ------
    ReferenceError
        If the speeds are not a rigid-body motion, a clutch or a dry friction
        cannot hold the load it must carry in steady state, or the static
        equations have no solution.

    Examples
    --------
    :func:`simulate_reference` builds the engine and keeps the operating point
    as ``.start``: a spring of 1000 N/m under 50 N starts 0.05 m deflected.

    >>> m = Model("mass")
    >>> ms, ks = m.parameters("m k")
    >>> m.add_body("mass", x=ms)
    >>> m.add_spring("spring", "mass", None, k=ks)
    >>> m.add_force("F", on="mass")
    >>> t = np.linspace(0.0, 0.1, 11)
    >>> sim = simulate_reference(m, {"m": 1.0, "k": 1000.0}, [], t, {"F": np.full(11, 50.0)})
    >>> round(float(sim.start.q[0]), 12), sim.start.start
    (0.05, 'steady')
    """
    n = engine.n
    R, Kt = _rigid_modes(engine)
    v0 = _rigid_velocity(engine, R, speeds)
    u0, _ = engine.u(engine.time[0])
    q_gauge = np.zeros(n) if gauge is None else np.asarray(gauge, dtype=float)
    if start == "rest":
        q0 = q_gauge.copy()
        modes = tuple(_initial_mode(engine, law, q0, v0, u0) for law in engine.laws)
        y = _stick_exactly(engine, np.concatenate([q0, v0, np.zeros(engine.nz)]), modes)
        a = engine.evaluate(engine.time[0], y, modes)[0]
        return _point(engine, y, modes, a, np.nan, "rest")
    if start != "steady":
        raise ReferenceError(f"start={start!r} must be 'steady' or 'rest'")
    modes_v = tuple(_initial_mode(engine, law, np.zeros(n), v0, u0) for law in engine.laws)
    # forces that follow from the motion alone (damping, sliding friction), and the rigid-body
    # acceleration they leave, with dry frictions to ground that are stuck as constraints
    F = engine.B0 @ u0 - engine.C @ v0
    for law, mode in zip(engine.laws, modes_v, strict=True):
        if isinstance(law, _Friction) and not (mode == "stuck"):
            F -= law.g * law.force(mode, 0.0, law.g @ v0, 0.0, 0.0, engine.sig)[0]
    alpha, ground = _rigid_acceleration(engine, R, F, modes_v)
    a_rigid = R @ alpha if R.size else np.zeros(n)
    Frest = F - engine.M @ a_rigid
    for i, phi in ground.items():
        Frest -= engine.laws[i].g * phi
    q0 = _static_deflection(engine, R, Kt, Frest, q_gauge, u0, v0)
    modes = tuple(_initial_mode(engine, law, q0, v0, u0) for law in engine.laws)
    y = np.concatenate([q0, v0, np.zeros(engine.nz)])
    for i, law in enumerate(engine.laws):
        if isinstance(law, _Clutch):
            d, dd, z = engine.law_state(i, engine.time[0], y)
            phi = law.force("stuck", d, dd, z, engine.time[0], engine.sig)[0]
            cap = law.rs * law.capacity(engine.time[0], engine.sig)
            if abs(phi) > cap:
                raise ReferenceError(
                    f"{law.name}: the steady state needs {phi:.6g} through the clutch, more than "
                    f"its static capacity {cap:.6g}: the record does not start in steady state "
                    "(start='rest' with a settling window, or a smaller initial load)"
                )
    y = _stick_exactly(engine, y, modes)
    a = engine.evaluate(engine.time[0], y, modes)[0]
    scale = max(np.max(np.abs(engine.B0 @ u0)), np.max(np.abs(engine.K @ q0)), 1e-300)
    residual = float(np.max(np.abs(engine.M @ (a - a_rigid))) / scale)
    return _point(engine, y, modes, a_rigid, residual, "steady")


def _point(engine, y, modes, a_rigid, residual, start):
    forces = {}
    lam = engine.constraint_forces(engine.time[0], y, modes)
    for i, (law, mode) in enumerate(zip(engine.laws, modes, strict=True)):
        d, dd, z = engine.law_state(i, engine.time[0], y)
        forces[law.name] = float(
            lam[i] if i in lam else law.force(mode, d, dd, z, engine.time[0], engine.sig)[0]
        )
    q, v, z = engine.split(y)
    return OperatingPoint(q.copy(), v.copy(), z.copy(), a_rigid, modes, forces, residual, start)


def _rigid_velocity(engine, R, speeds):
    n = engine.n
    if not speeds:
        return np.zeros(n)
    if not R.size:
        raise ReferenceError(
            "initial speeds given, but the model has no rigid-body mode (it cannot turn at a "
            "steady speed)"
        )
    idx = np.array(list(speeds))
    target = np.array([float(speeds[i]) for i in idx])
    c, *_ = np.linalg.lstsq(R[idx], target, rcond=None)
    v0 = R @ c
    err = np.max(np.abs(v0[idx] - target)) if idx.size else 0.0
    if err > 1e-9 * max(np.max(np.abs(target)), 1e-300):
        raise ReferenceError(
            f"initial speeds {dict(speeds)} are not a rigid-body motion of the model (the DOFs "
            "would have to slip); give the speed of one DOF"
        )
    return v0


def _rigid_acceleration(engine, R, F, modes):
    if not R.size:
        return np.zeros(0), {}
    ground = [
        i
        for i, (law, m) in enumerate(zip(engine.laws, modes, strict=True))
        if isinstance(law, _Friction) and m == "stuck" and np.any(np.abs(law.g @ R) > 1e-12)
    ]
    A = R.T @ engine.M @ R
    b = R.T @ F
    if not ground:
        return np.linalg.solve(A, b), {}
    Gr = np.array([engine.laws[i].g @ R for i in ground])
    r = R.shape[1]
    kkt = np.block([[A, Gr.T], [Gr, np.zeros((len(ground), len(ground)))]])
    sol = np.linalg.lstsq(kkt, np.concatenate([b, np.zeros(len(ground))]), rcond=None)[0]
    alpha, phis = sol[:r], sol[r:]
    out = {}
    for i, phi in zip(ground, phis, strict=True):
        law = engine.laws[i]
        if abs(phi) > law.static_level * (1 + 1e-12):
            raise ReferenceError(
                f"{law.name}: holding the initial load needs {phi:.6g}, more than the static "
                f"friction {law.static_level:.6g}: the record does not start at rest in steady "
                "state (give an initial speed, or start='rest' with a settling window)"
            )
        out[i] = float(phi)
    return alpha, out


def _static_deflection(engine, R, Kt, Frest, q_gauge, u0, v0, eps=1e-9, x0=None):
    """Solve ``K q + sum g phi(g q + h u0) = Frest`` with the rigid-body gauge fixed.

    A lash inside its band carries no force and leaves its two sides free to
    shift against each other; a centring stiffness ``eps * k`` inside the band
    picks the middle of the band there (its force error, at most ``eps k b/2``,
    is part of the reported residual).
    """
    n, r = engine.n, R.shape[1]
    MR = engine.M @ R
    laws = [(law, law.h @ u0) for law in engine.laws]

    def fun(x):
        q, lam = x[:n], x[n:]
        res = engine.K @ q - Frest + MR @ lam
        J = engine.K.copy()
        for law, _hu in laws:
            f, grad = law.static_load(q, v0, u0, eps)
            res = res + law.g * f
            J = J + np.outer(law.g, grad)
        top = np.hstack([J, MR])
        bottom = np.hstack([MR.T, np.zeros((r, r))])
        return np.concatenate([res, MR.T @ (q - q_gauge)]), np.vstack([top, bottom])

    if x0 is None:
        # start from the linear solution with every element engaged, on the loaded flank
        A = np.block([[Kt, MR], [MR.T, np.zeros((r, r))]])
        x0 = np.linalg.lstsq(A, np.concatenate([Frest, MR.T @ q_gauge]), rcond=None)[0]
        for law, hu in laws:
            if isinstance(law, _Lash):
                d = law.g @ x0[:n] + hu
                shift = law.half * np.sign(d) if d else 0.0
                x0[:n] += shift * law.g / (law.g @ law.g)
    sol = root(fun, x0, jac=True, method="hybr", options={"xtol": 1e-14})
    if eps and not any(
        isinstance(law, _Lash) and abs(law.g @ sol.x[:n] + hu) <= law.half for law, hu in laws
    ):
        # no lash rests inside its band: solve again without the centring stiffness, exactly
        return _static_deflection(engine, R, Kt, Frest, q_gauge, u0, v0, eps=0.0, x0=sol.x)
    res = fun(sol.x)[0]
    scale = max(np.max(np.abs(Frest)), np.max(np.abs(engine.K @ sol.x[:n])), 1e-300)
    if not np.all(np.isfinite(sol.x)) or np.max(np.abs(res[:n])) > 1e-8 * scale:
        raise ReferenceError(
            f"static equations under the initial load have no solution found ({sol.message}; "
            f"residual {np.max(np.abs(res[:n])):.3g})"
        )
    return sol.x[:n]


def _initial_mode(engine, law, q, v, u0):
    d, dd = law.delta(q, v, u0, np.zeros_like(u0))
    if isinstance(law, _Friction) and abs(dd) <= 1e-9 * max(np.max(np.abs(v)), 1e-300):
        dd = 0.0  # a rigid-body motion: the relative speed is zero to round-off
    return law.mode_at(d, dd)


def _stick_exactly(engine, y, modes):
    """Make the relative speed of every stuck friction exactly zero (momentum kept)."""
    for i in engine.stuck_set(modes):
        y = _project_stuck(engine, y, i)
    return y


# -- simulation ---------------------------------------------------------------------------


def simulate_reference(
    model,
    values,
    hidden,
    time,
    inputs,
    outputs=(),
    signals=None,
    speeds=None,
    start="steady",
    settling=None,
    method="Radau",
    rtol=1e-8,
    atol=None,
    max_events=20000,
):
    """Simulate a model with hidden laws from an absolute operating point.

    Parameters
    ----------
    model : nvhlib.core.model.Model
        The model (its linear part is taken from :class:`~nvhlib.linear.system.LinearSystem`).
    values : dict of str to float
        A value for every symbol [SI].
    hidden : sequence
        Hidden laws (:class:`GearLash`, :class:`CoulombFriction`,
        :class:`KneeSpring`, :class:`CubicSpring`, :class:`StickSlipClutch`,
        :class:`TyreCompliance`, :class:`EngineMount`, :class:`HookeJoint`).
    time : array_like, shape (N,)
        Sample times [s], increasing.
    inputs : dict of str to array_like, shape (N,)
        Every model input at the sample times [SI], held first-order between them.
    outputs : sequence of str
        Output specifications (``"velocity:engine"``, ``"acceleration:vehicle"``,
        ``"deformation:suspension"``, ``"force:driveshaft"``, ``"input:T_e"``,
        ``"body.dof"``, ``"ground"``).
    signals : dict of str to array_like, shape (N,), optional
        Measured signals the laws read (a clutch's clamp force) [SI].
    speeds : dict, optional
        Initial speed of DOFs (name or index -> rad/s or m/s).
    start : {"steady", "rest"}
        Start at the steady state with the nonlinear elements (default), or
        at zero deflections (then ``settling`` is required).
    settling : float, optional
        Declared settling window [s] of a record that does not start in
        steady state.
    method : str
        ``solve_ivp`` method (``"Radau"``, ``"BDF"``, ``"LSODA"`` use the
        analytic Jacobian; ``"DOP853"``, ``"RK45"`` for an independent check).
    rtol : float
        Relative tolerance [1].
    atol : float or array_like, optional
        Absolute tolerance [SI of the state]; default ``rtol`` times the
        deflection and speed scales of the case.
    max_events : int
        Largest number of located switches before the run is refused as
        chattering.

    Returns
    -------
    ReferenceSimulation
        States, outputs and the located events at the sample times.

    Raises
    ------
    ReferenceError
        For an element it cannot run, a missed event, an event that fails its
        check, chattering, or a start that cannot be steady.

    Examples
    --------
    A disc turning at 10 rad/s that dry friction of 2 N m stops (J = 0.5 kg m^2):
    it stops at J w / T = 2.5 s.

    >>> m = Model("disc")
    >>> J, c = m.parameters("J c")
    >>> m.add_body("disc", theta=J)
    >>> m.add_damper("bearing", "disc", None, c=c)
    >>> t = np.linspace(0.0, 4.0, 401)
    >>> sim = simulate_reference(m, {"J": 0.5, "c": 0.0},
    ...     [CoulombFriction(("disc", None), level=2.0)], t, {}, outputs=["velocity:disc"],
    ...     speeds={"disc.theta": 10.0})
    >>> round(float(sim.events[0][0]), 9), sim.events[0][2:]
    (2.5, ('slip+', 'stuck'))
    """
    t = np.asarray(time, dtype=float)
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0):
        raise ReferenceError("time must be a one-dimensional increasing array of 2+ samples")
    if start == "rest" and not (settling is not None and settling > 0):
        raise ReferenceError(
            "a record started out of steady state (start='rest') needs a declared settling "
            "window: settling=<seconds>"
        )
    truth, vals = truth_model(model, values, hidden)
    lin = LinearSystem(truth, vals)
    engine = _Engine(lin, hidden, t, inputs, signals)
    for spec in outputs:
        _output_row(engine, spec)  # refuse an unknown output before integrating
    speed_idx = {_dof_index(lin, k): v for k, v in (speeds or {}).items()}
    point = operating_point(engine, speed_idx, start)
    q_scale, v_scale = _scales(engine, point)
    for law in engine.laws:
        law.scale_v = v_scale
    if atol is None:
        atol = np.concatenate(
            [
                np.full(engine.n, rtol * q_scale),
                np.full(engine.n, rtol * v_scale),
                np.full(engine.nz, rtol * q_scale),
            ]
        )
    y = np.concatenate([point.q, point.v, point.z])
    modes = point.modes
    t0, events, pieces = t[0], [], []
    max_step = (t[-1] - t[0]) / (t.size - 1)
    while True:
        fun, jac = engine.rhs(modes)
        evs = engine.event_functions(modes)
        options = {"jac": jac} if method in ("Radau", "BDF", "LSODA") else {}
        sol = solve_ivp(
            fun,
            (t0, t[-1]),
            y,
            method=method,
            events=evs or None,
            dense_output=True,
            rtol=rtol,
            atol=atol,
            max_step=max_step,
            first_step=min(1e-3 * max_step, 0.5 * (t[-1] - t0)),  # never below round-off of t
            **options,
        )
        if sol.status < 0:
            raise ReferenceError(f"integration failed at t = {sol.t[-1]:.9g} s: {sol.message}")
        pieces.append((t0, sol.t[-1], sol.sol, modes))
        if sol.status == 0:
            break
        k = min(
            (j for j in range(len(evs)) if sol.t_events[j].size), key=lambda j: sol.t_events[j][0]
        )
        te, ye = sol.t_events[k][0], sol.y_events[k][0]
        i, label = evs[k].tag
        _verify_event(engine, evs[k], te, ye, sol.sol, t0)
        old = modes[i]
        modes, ye = _switch(engine, modes, i, label, te, ye)
        events.append((float(te), i, old, modes[i]))
        if len(events) > max_events:
            raise ReferenceError(
                f"{engine.laws[i].name}: more than {max_events} switches (chattering near "
                f"t = {te:.6g} s)"
            )
        t0, y = te, ye
    Y = np.empty((t.size, y.size))
    A = np.empty((t.size, engine.n))
    sample_modes = []
    for a, b, dense, m in pieces:
        idx = np.flatnonzero((t >= a) & (t <= b))
        if idx.size:
            Y[idx] = dense(t[idx]).T
            for j in idx:
                A[j] = engine.evaluate(t[j], Y[j], m)[0]
                sample_modes.append((j, m))
    _check_regions(engine, t, Y, sample_modes)
    out = {spec: _evaluate_output(engine, spec, t, Y, A, sample_modes) for spec in outputs}
    solver = {"method": method, "rtol": rtol, "events": len(events), "checked": True}
    if settling:
        solver["settling_window_s"] = float(settling)
    n = engine.n
    return ReferenceSimulation(
        t,
        Y[:, :n],
        Y[:, n : 2 * n],
        A,
        Y[:, 2 * n :],
        out,
        events,
        list(lin.dof_names),
        point,
        solver,
    )


def _scales(engine, point):
    """Deflection and speed scales of the case, for the absolute tolerances."""
    u0 = engine.u(engine.time[0])[0]
    defl = [abs(law.g @ point.q + law.h @ u0) for law in engine.laws]
    for law in engine.laws:
        defl += [getattr(law, "half", 0.0), getattr(law, "up", 0.0)]
    lin = engine.lin
    if lin.connections:
        om = lin.output_map([f"deformation:{c}" for c in lin.connections])
        defl += list(np.abs(om.Yq @ point.q + om.Yu @ u0))
    _R, Kt = _rigid_modes(engine)
    stiff = float(np.max(np.abs(np.diag(Kt)), initial=0.0))
    if stiff > 0 and engine.U.size:
        defl.append(float(np.max(np.abs(engine.B0 @ engine.U))) / stiff)
    q_scale = max(defl, default=0.0)
    if not q_scale > 0:
        q_scale = 1.0  # nothing loads or moves the model: any unit scale will do
    w2 = np.abs(np.linalg.eigvals(np.linalg.solve(engine.M, Kt)))
    omega = math.sqrt(max(float(np.max(w2, initial=0.0)), 1.0))
    v_scale = max(q_scale * omega, float(np.max(np.abs(point.v), initial=0.0)) * 1e-3)
    return q_scale, v_scale


def _verify_event(engine, ev, te, ye, dense, t0):
    """A located event: zero of its function, opposite sign just before."""
    law = engine.laws[ev.tag[0]]
    value = ev(te, ye)
    h = max(1e-9 * max(abs(te), 1.0), 1e-12)
    before = ev(max(te - h * 1e3, t0), dense(max(te - h * 1e3, t0))) if te - t0 > h * 1e3 else None
    scale = max(abs(ev(t0, dense(t0))), abs(before or 0.0), 1e-300)
    if abs(value) > 1e-6 * scale + 1e-12:
        raise ReferenceError(
            f"{law.name}: event {ev.tag[1]!r} at t = {te:.9g} s is not located (switching "
            f"function {value:.3g})"
        )
    if before is not None and ev.direction and np.sign(before) == np.sign(ev.direction):
        raise ReferenceError(
            f"{law.name}: event {ev.tag[1]!r} at t = {te:.9g} s has no sign change before it"
        )


def _switch(engine, modes, i, label, te, ye):
    """New modes after an event at law ``i``; stuck frictions are re-checked."""
    modes = list(modes)
    law = engine.laws[i]
    d, dd, z = engine.law_state(i, te, ye)
    if isinstance(law, _Friction):
        if label == "breakaway":
            lam = engine.constraint_forces(te, ye, tuple(modes))[i]
            modes[i] = "slip+" if lam > 0 else "slip-"
        else:  # stopped: stick if the friction can hold what is needed, else reverse
            ye = _project_stuck(engine, ye, i)
            trial = tuple(modes[:i] + ["stuck"] + modes[i + 1 :])
            lam = engine.constraint_forces(te, ye, trial)[i]
            if abs(lam) <= law.static_level:
                modes[i] = "stuck"
            else:
                modes[i] = "slip+" if lam > 0 else "slip-"
    else:
        modes[i] = law.switch(modes[i], label, d, dd, z, te, engine.sig)
    return _settle(engine, tuple(modes), te, ye), ye


def _settle(engine, modes, t, y):
    """After a switch, let every stuck element that can no longer hold its load slip."""
    for _ in range(len(engine.laws) + 1):
        changed = False
        lam = engine.constraint_forces(t, y, modes)
        for i, (law, mode) in enumerate(zip(engine.laws, modes, strict=True)):
            if mode != "stuck":
                continue
            if isinstance(law, _Friction) and abs(lam[i]) > law.static_level * (1 + 1e-9):
                new = "slip+" if lam[i] > 0 else "slip-"
            elif isinstance(law, _Clutch):
                d, dd, z = engine.law_state(i, t, y)
                phi = law.force("stuck", d, dd, z, t, engine.sig)[0]
                if abs(phi) <= law.rs * law.capacity(t, engine.sig) * (1 + 1e-9):
                    continue
                new = "slip+" if phi > 0 else "slip-"
            else:
                continue
            modes = modes[:i] + (new,) + modes[i + 1 :]
            changed = True
            break
        if not changed:
            return modes
    raise ReferenceError(f"modes do not settle after a switch at t = {t:.9g} s")


def _project_stuck(engine, y, i):
    """Make the relative speed of a friction that sticks exactly zero (momentum kept)."""
    n = engine.n
    g = engine.laws[i].g
    v = y[n : 2 * n]
    Mi_g = engine.Minv @ g
    v = v - Mi_g * (g @ v) / (g @ Mi_g)
    y = y.copy()
    y[n : 2 * n] = v
    return y


def _check_regions(engine, t, Y, sample_modes, tol=1e-6):
    """Every law must be in the region its mode allows at every sample (no missed event)."""
    for j, modes in sample_modes:
        for i, (law, mode) in enumerate(zip(engine.laws, modes, strict=True)):
            d, dd, z = engine.law_state(i, t[j], Y[j])
            if isinstance(law, _Friction):
                if mode == "stuck":
                    lam = engine.constraint_forces(t[j], Y[j], modes)[i]
                    bad = abs(lam) - law.static_level * (1 + tol)
                    bad = bad / law.static_level
                else:
                    bad = law.violation(mode, d, dd, z, t[j], engine.sig, tol, law.scale_v)
            else:
                bad = law.violation(mode, d, dd, z, t[j], engine.sig, tol)
            if bad > 0:
                raise ReferenceError(
                    f"{law.name}: missed event: mode {mode!r} does not hold at t = {t[j]:.9g} s"
                )


def _output_row(engine, spec):
    lin = engine.lin
    if spec == "ground":
        return None
    kind, _, target = spec.rpartition(":")
    if kind == "force" and target in engine.replaced:
        return (
            "law",
            next(i for i, law in enumerate(engine.laws) if law.name == engine.replaced[target]),
        )
    try:
        return ("linear", lin.output_map([spec]))
    except ValueError as exc:
        raise ReferenceError(f"output {spec!r}: {exc}") from None


def _evaluate_output(engine, spec, t, Y, A, sample_modes):
    n = engine.n
    row = _output_row(engine, spec)
    if row is None:
        return np.zeros(t.size)
    U = np.array([engine.u(tt)[0] for tt in t]).reshape(t.size, -1)
    Ud = np.array([engine.u(tt)[1] for tt in t]).reshape(t.size, -1)
    if row[0] == "law":
        i = row[1]
        law = engine.laws[i]
        out = np.empty(t.size)
        for j, modes in sample_modes:
            d, dd, z = engine.law_state(i, t[j], Y[j])
            out[j] = law.force(modes[i], d, dd, z, t[j], engine.sig)[0]
        return out
    om = row[1]
    q, v = Y[:, :n], Y[:, n : 2 * n]
    y = q @ om.Yq[0] + v @ om.Yv[0] + A @ om.Ya[0]
    if U.shape[1]:
        y = y + U @ om.Yu[0] + Ud @ om.Yw[0]
    return y


# -- sites ----------------------------------------------------------------------------------


def _lever(lin, site, name):
    """Lever ``g`` (n,), input lever ``h`` (m,) and the connection name (or None)."""
    n, m = lin.n, len(lin.inputs)
    if isinstance(site, str):
        if site not in lin.connections:
            raise ReferenceError(
                f"{name}: site {site!r} is not a connection of the model ({lin.connections})"
            )
        om = lin.output_map([f"deformation:{site}"])
        return om.Yq[0].copy(), om.Yu[0].copy(), site
    if isinstance(site, tuple) and len(site) == 2:
        g = np.zeros(n)
        for sign, end in ((1.0, site[0]), (-1.0, site[1])):
            if end is not None:
                g[_dof_index(lin, end, name)] += sign
        if not np.any(g):
            raise ReferenceError(f"{name}: site {site!r} connects nothing")
        return g, np.zeros(m), None
    g = np.asarray(site, dtype=float)
    if g.shape != (n,) or not np.any(g):
        raise ReferenceError(
            f"{name}: site must be a connection name, a pair of DOFs or a lever of shape ({n},)"
        )
    return g, np.zeros(m), None


def _yoke_lever(lin, conn, name, mounted=False):
    """Lever of the absolute rotation of a connection's port ``a`` (a rotational body).

    In a housing on mounts (``mounted``) a gear-driven body turns by
    :math:`\\theta_1/i + (1 - 1/i)\\theta_h` (see :class:`EngineMount`).
    """
    end = lin.model.elements[conn].a
    body = end.partition(".")[0] if isinstance(end, str) else None
    if body not in lin.model.bodies:
        raise ReferenceError(f"{name}: port a of {conn!r} must be a rotational body, got {end!r}")
    dof = end.partition(".")[2] or next(iter(lin.model.bodies[body].coordinates))
    if dof not in ("theta", "pitch"):
        raise ReferenceError(f"{name}: port a of {conn!r} is not a rotation ({end!r})")
    lever = lin.output_map([f"{body}.{dof}"]).Yq[0].copy()
    model = lin.model
    for g in model.gear_constraints if mounted else ():
        if model.resolve_dof(g.driven)[0] == body:
            ratio = sp.sympify(g.ratio, strict=True)
            ratio = float(ratio.subs({s: lin.parameters[str(s)] for s in ratio.free_symbols}))
            lever += (1 - 1 / ratio) * lin.output_map(["housing.theta"]).Yq[0]
    return lever


def _dof_index(lin, dof, name="speeds"):
    if isinstance(dof, (int, np.integer)) and 0 <= dof < lin.n:
        return int(dof)
    if isinstance(dof, str):
        full = (
            dof
            if "." in dof
            else next((d for d in lin.dof_names if d.partition(".")[0] == dof), dof)
        )
        if full in lin.dof_names:
            return lin.dof_names.index(full)
    raise ReferenceError(f"{name}: unknown DOF {dof!r} (have {lin.dof_names})")


def _connection_kc(lin, conn):
    om_d = lin.output_map([f"deformation:{conn}"])
    om_f = lin.output_map([f"force:{conn}"])
    g = om_d.Yq[0]
    gg = g @ g
    return float(om_f.Yq[0] @ g / gg), float(om_f.Yv[0] @ g / gg)


def _signal_array(inputs, name, time):
    if name not in inputs:
        raise ReferenceError(f"no values for model input {name!r} (have {sorted(inputs)})")
    arr = np.asarray(inputs[name], dtype=float)
    if arr.shape != time.shape or not np.all(np.isfinite(arr)):
        raise ReferenceError(f"input {name!r} must be finite with shape {time.shape}")
    return arr


def _law_name(spec):
    site = spec.site
    if isinstance(site, np.ndarray):
        site = "lever " + np.array2string(site, precision=4)
    return f"{type(spec).__name__} at {site!r}"


def _positive(value, what):
    if value is None or not (isinstance(value, (int, float, np.floating)) and value > 0):
        raise ReferenceError(f"{what} must be a positive number, got {value!r}")


# -- the book's scenarios -----------------------------------------------------------------


def scenario_record(
    name,
    hidden=(),
    initial_load=None,
    duration=5.0,
    seed=0,
    noise=0.02,
    values=None,
    speed=None,
    start="steady",
    settling=None,
    method="Radau",
    rtol=1e-8,
):
    """A labelled synthetic record of a book scenario, made by this reference simulator.

    The scenario (:func:`nvhlib.identification.scenarios.get_scenario`) gives
    the model, its values, the channels and the excitation; ``hidden`` the
    truth the scenario's model lacks.  The record starts in steady state at
    the initial load and the operating speed (the scenario's, unless
    ``speed`` is given), in absolute coordinates: speed channels read
    absolute speeds.  White Gaussian noise is added to every output (its
    standard deviation ``noise`` times the channel's, or the scenario's
    noise floor where larger).

    Parameters
    ----------
    name : str or nvhlib.identification.scenarios.Scenario
        Scenario name (``"tipin_shuffle"``, ``"clutch_stickslip"``, ``"quarter_car"``),
        or a scenario (a user's own, not registered).
    hidden : sequence
        Hidden laws (see the module docstring).
    initial_load : dict of str to float, optional
        Input channel -> value at the start [SI]; the channel is shifted by a
        constant so that its first sample has this value (a record logged
        under that load).
    duration : float
        Record length [s].
    seed : int
        Seed of ``numpy.random.default_rng`` (excitation and noise).
    noise : float
        Relative noise [1] (0 gives a clean record).
    values : dict of str to float, optional
        Values overriding the scenario's [SI].
    speed : float, optional
        Initial speed of the scenario's speed DOF [rad/s].
    start : {"steady", "rest"}
        See :func:`simulate_reference`.
    settling : float, optional
        Settling window [s] (required with ``start="rest"``).
    method : str
        Integrator (see :func:`simulate_reference`).
    rtol : float
        Relative tolerance [1].

    Returns
    -------
    nvhlib.identification.measurement.Measurement
        ``metadata["synthetic"]`` names the generator, the hidden truth, the
        operating point and the solver; ``metadata["description"]`` says it
        is synthetic.

    Examples
    --------
    >>> rec = scenario_record("tipin_shuffle", [GearLash("driveshaft", gap=0.05)],
    ...                       initial_load={"T_e": 10.0}, duration=1.0, noise=0.0)
    >>> rec.metadata["synthetic"]["generator"]
    'nvhlib.identification.reference.scenario_record'
    >>> rec.metadata["synthetic"]["operating_point"]["modes"]
    ['contact+']
    """
    from nvhlib.identification.scenarios import GROUND, get_scenario

    sc = get_scenario(name) if isinstance(name, str) else name
    rng = np.random.default_rng(seed)
    fs = sc.sample_rate
    time = np.arange(int(round(duration * fs))) / fs
    channels = {ch: np.asarray(x, dtype=float) for ch, x in sc.excitation(time, rng).items()}
    for ch, level in (initial_load or {}).items():
        if ch not in channels:
            raise ReferenceError(f"initial_load: {ch!r} is not an input channel ({list(channels)})")
        channels[ch] = channels[ch] + (float(level) - channels[ch][0])
    vals = dict(sc.values)
    vals.update(values or {})
    model = sc.factory()
    truth, _v = truth_model(model, vals, hidden)
    inputs = {model_input: channels[ch] for ch, (model_input, _u) in sc.inputs.items()}
    lin_inputs = set(LinearSystem(truth, _v).inputs)
    signals = {ch: x for ch, x in channels.items() if sc.inputs[ch][0] not in lin_inputs}
    inputs = {k: x for k, x in inputs.items() if k in lin_inputs}
    specs = {}
    for ch, (spec, _scale, _unit) in sc.outputs.items():
        options = (spec,) if isinstance(spec, str) else tuple(spec)
        specs[ch] = next((o for o in options if o == GROUND or _names_body(o, truth)), None)
        if specs[ch] is None:
            raise ReferenceError(
                f"output channel {ch!r}: {options} name nothing in the truth model"
            )
    speeds = None
    if sc.speed is not None:
        _ch, dof = sc.speed
        speeds = {dof: sc.operating_speed if speed is None else float(speed)}
    sim = simulate_reference(
        model,
        vals,
        hidden,
        time,
        inputs,
        list(set(specs.values())),
        signals=signals,
        speeds=speeds,
        start=start,
        settling=settling,
        method=method,
        rtol=rtol,
    )
    noisy = {}
    for ch, (_s, scale, _u) in sc.outputs.items():
        y = scale * sim.outputs[specs[ch]]
        sd = noise * np.std(y)
        if noise > 0:
            sd = max(sd, sc.noise_floor.get(ch, 0.0))
        noisy[ch] = y + sd * rng.standard_normal(time.size)
    units = {"time": "s", **{ch: u for ch, (_n, u) in sc.inputs.items()}}
    units.update({ch: u for ch, (_s, _f, u) in sc.outputs.items()})
    point = sim.start
    how = {
        "generator": "nvhlib.identification.reference.scenario_record",
        "simulator": "independent reference: LinearSystem matrices plus its own hidden laws, "
        f"scipy solve_ivp ({method}, rtol {rtol:g}) with located and checked events",
        "seed": seed,
        "duration_s": duration,
        "noise_relative": noise,
        "truth": {
            "hidden": [_describe(h) for h in hidden],
            "values": {k: float(v) for k, v in vals.items()},
        },
        "operating_point": {
            "start": point.start,
            "initial_inputs": {ch: float(x[0]) for ch, x in channels.items()},
            "speeds": {k: float(v) for k, v in (speeds or {}).items()},
            "modes": list(point.modes),
            "forces": point.forces,
            "residual": point.residual,
        },
        "events": len(sim.events),
    }
    if settling:
        how["settling_window_s"] = float(settling)
    return Measurement(
        time,
        channels,
        noisy,
        units,
        scenario=sc.name,
        metadata={
            "synthetic": how,
            "description": f"SYNTHETIC record of scenario {sc.name} "
            "made by the independent reference simulator (nvhlib.identification.reference)",
        },
    )


def _names_body(spec, model):
    kind, _, target = spec.rpartition(":")
    if kind in ("force", "deformation"):
        return target in model.elements
    if kind == "input":
        return target in model.inputs
    return target.partition(".")[0] in model.bodies


def _describe(law):
    out = {"law": type(law).__name__}
    for key, value in asdict(law).items():
        if isinstance(value, np.ndarray):
            value = value.tolist()
        elif isinstance(value, tuple):
            value = list(value)
        out[key] = value
    return out
