"""Calibration of declared free parameters against a measurement.

:class:`Problem` binds a model (a scenario's, possibly with effects added), a
full parameter set, the free parameters and a measurement; its residual is
the difference between measured and simulated outputs over a training
window, each channel divided by the standard deviation of its measured
signal so that channels in different units weigh alike.  :func:`calibrate`
minimises the sum of squares with ``scipy.optimize.least_squares``
(trust-region reflective, bounds, finite-difference Jacobian) in the
logarithms of the parameters, so that a factor of two up or down costs the
same.  It stops when a step changes the log-parameters by less than
``xtol = 1e-3`` (0.1 % of each value) or the cost by less than
``ftol = 1e-4`` relative: below the statistical uncertainty of the
estimates (0.2 % and more for the book's records; their errors against the
truth are 1-8 % at 2 % noise), and a 0.01 % change of the cost moves the BIC
by :math:`N \\cdot 10^{-4}` (0.1-0.3 for the book's records) against the margin
of 10 a claim needs.  Tolerances of 1e-4 and 1e-6 cost twice the simulations
and move the claimed candidates' estimates on the ladder record of the tests
by 0.3 % at most (an unclaimed candidate whose cost is flat in a parameter
moves more: the flatness is what its identifiability flag reports).

Uncertainty.  With :math:`J` the Jacobian of the residual with respect to
:math:`\\log p` at the optimum and :math:`s^2 = \\lVert r\\rVert^2/(N - n_p)`,

.. math::

    \\operatorname{cov}(\\log p) \\approx s^2 (J^\\mathsf{T}J)^{-1},

so :math:`\\sigma_{\\log p}` is the relative standard deviation of
:math:`p`.  This assumes white residuals; a structural error makes them
coloured and the true uncertainty larger (the diagnosis reports residual
whiteness for that reason).  A parameter is flagged **not identifiable**
when its relative :math:`\\sigma` exceeds 50 % or the smallest singular value
of :math:`J` is below :math:`10^{-6}` of the largest (its direction is
then named).
"""

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from nvhlib.errors import SimulationError
from nvhlib.identification.operating_point import operating_velocity, rigid_velocity
from nvhlib.identification.problem import Problem, ProblemSimulation, build_problem
from nvhlib.sweep import single_thread_blas

__all__ = [
    "Problem",
    "ProblemSimulation",
    "CalibrationResult",
    "calibrate",
    "calibrate_multistart",
    "build_problem",
    "identifiability",
    "trial_residuals",
    "operating_velocity",
    "rigid_velocity",
]

#: Termination of the local search (see the module docstring): a step of the
#: unit-free log-parameters below XTOL relative, or a relative fall of the cost
#: below FTOL.
XTOL, FTOL = 1e-3, 1e-4
#: Finite-difference step of the Jacobian in the unit-free log-parameters
#: (``least_squares``' ``diff_step``: relative to max(1, |x|)).
DIFF_STEP = 1e-3


@dataclass
class CalibrationResult:
    """Outcome of :func:`calibrate`.

    Attributes
    ----------
    values : dict of str to float
        Full parameter set with the calibrated values [SI].
    estimates : dict of str to float
        Calibrated free parameters [SI].
    sigma : dict of str to float
        Relative standard deviation of each estimate [1].
    identifiable : dict of str to bool
    warnings : list of str
        Non-identifiable parameters, bounds reached, and what to do about it.
    cost : float
        Half the sum of squared normalised residuals over the training window.
    n_samples : int
        Number of residual samples.
    nfev : int
        Simulations used.
    free : list of FreeParameter
    """

    values: dict
    estimates: dict
    sigma: dict
    identifiable: dict
    warnings: list
    cost: float
    n_samples: int
    nfev: int
    free: list = field(default_factory=list)

    def table(self):
        """Return rows ``(name, value, unit, sigma %, identifiable)`` in display units."""
        rows = []
        for p in self.free:
            v, unit = p.shown(self.estimates[p.name])
            rows.append((p.name, v, unit, 100 * self.sigma[p.name], self.identifiable[p.name]))
        return rows

    def __str__(self):
        lines = [f"{'parameter':<22}{'value':>12}  {'unit':<10}{'sigma':>8}"]
        for name, v, unit, sig, ok in self.table():
            flag = "" if ok else "  NOT IDENTIFIABLE"
            lines.append(f"{name:<22}{v:12.4g}  {unit:<10}{sig:7.1f}%{flag}")
        return "\n".join(lines)


def calibrate(problem, start=None, max_nfev=None, progress=False):
    """Least-squares calibration of the free parameters of a problem.

    Parameters
    ----------
    problem : Problem
    start : dict, optional
        Starting values of (some) free parameters [SI]; default their nominal.
    max_nfev : int, optional
        Budget of simulations (default ``40 (n_p + 1)``).
    progress : bool
        Print one line per 10 simulations (for terminals; notebooks use the
        diagnosis progress bar).

    Returns
    -------
    CalibrationResult

    Examples
    --------
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> from nvhlib.identification.synthetic import make_record
    >>> sc = get_scenario("quarter_car")
    >>> rec = make_record(sc, time=3.0, noise=0.0, perturb=0.0, seed=1)
    >>> res = calibrate(build_problem(sc, rec))
    >>> round(res.estimates["k_s"] / sc.values["k_s"], 3)
    1.0
    """
    single_thread_blas()
    free = problem.free
    names = [p.name for p in free]
    start = dict(start or {})
    # x = log(p / p_ref), p_ref the geometric mean of the bounds: a unit-free,
    # order-one coordinate, so that least_squares' relative tolerances and
    # finite-difference steps (relative to max(1, |x|)) do not depend on the units
    # or the size of the machine, as they would in log p
    ref = np.array([0.5 * math.log(p.lower * p.upper) for p in free])
    x0 = np.array(
        [math.log(start.get(p.name, problem.values.get(p.name, p.nominal))) for p in free]
    )
    lo, hi = (np.array([math.log(getattr(p, b)) for p in free]) - ref for b in ("lower", "upper"))
    x0 = np.clip(x0 - ref, lo + 1e-9, hi - 1e-9)
    count, failed = [0], []

    def values_of(x):
        vals = dict(problem.values)
        vals.update({n: math.exp(v) for n, v in zip(names, x + ref, strict=True)})
        return vals

    def fun(x):
        count[0] += 1
        if progress and count[0] % 10 == 0:
            print(f"  calibration: {count[0]} simulations", flush=True)
        r = trial_residuals(problem, values_of(x), failed)
        return np.where(np.isfinite(r), r, 1e6)

    if not names:
        r = fun(x0)
        return CalibrationResult(
            dict(problem.values), {}, {}, {}, [], 0.5 * float(r @ r), r.size, 1, []
        )
    res = least_squares(
        fun,
        x0,
        bounds=(lo, hi),
        method="trf",
        diff_step=DIFF_STEP,
        x_scale=1.0,
        max_nfev=max_nfev or 40 * (len(names) + 1),
        # tolerances: see the module docstring
        xtol=XTOL,
        ftol=FTOL,
    )
    sig, identifiable, warnings = identifiability(res.jac, res.cost, free, res.x + ref)
    if failed:
        warnings.append(
            f"{len(failed)} trial parameter sets not simulated, scored as misfits: {failed[0]}"
        )
    vals = values_of(res.x)
    fitted = {n: vals[n] for n in names}
    return CalibrationResult(
        vals, fitted, sig, identifiable, warnings, float(res.cost), int(res.fun.size),
        int(count[0]), list(free),
    )  # fmt: skip


def trial_residuals(problem, parameters, failed):
    """Return the residuals of one trial parameter set, NaN where the simulator cannot run it.

    A calibration explores parameter sets far from the truth, where the
    simulator may meet an event it cannot locate or a chattering contact
    (:class:`nvhlib.errors.SimulationError`).  Such a trial is a misfit,
    not the end of the fit: its residuals are NaN (the callers score NaN as
    a large misfit) and its message is appended to ``failed``.

    Parameters
    ----------
    problem : nvhlib.identification.problem.Problem
        The calibration problem.
    parameters : dict of str to float
        Values of the model symbols [SI].
    failed : list of str
        Messages of the failed trials so far (appended to).

    Returns
    -------
    ndarray
        The residuals of :meth:`~nvhlib.identification.problem.Problem.residuals`
        [1], all NaN for a failed trial.

    Examples
    --------
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> from nvhlib.identification.synthetic import make_record
    >>> sc = get_scenario("quarter_car")
    >>> problem = build_problem(sc, make_record(sc, time=2.0, seed=1))
    >>> failed = []
    >>> bool(np.isfinite(trial_residuals(problem, problem.values, failed)).all()), failed
    (True, [])
    """
    try:
        return problem.residuals(parameters)
    except SimulationError as exc:
        failed.append(str(exc))
        return np.full(problem.residual_size(), np.nan)


def identifiability(jacobian, cost, free, x):
    """Relative standard deviations, identifiability flags and warnings of a least-squares fit.

    With :math:`J` the Jacobian of the residual with respect to :math:`\\log p`
    at the optimum and :math:`s^2 = \\lVert r\\rVert^2/(N - n_p)`,
    :math:`\\operatorname{cov}(\\log p) \\approx s^2 (J^\\mathsf{T}J)^{-1}`.
    A parameter is **not identifiable** when its relative :math:`\\sigma`
    exceeds 50 %, or its column of :math:`J` is below :math:`10^{-6}` of the
    largest (it does not move the outputs).

    Parameters
    ----------
    jacobian : ndarray, shape (N, n_p)
        :math:`J` at the optimum.
    cost : float
        Half the sum of squared residuals.
    free : list of FreeParameter
        The parameters, in the columns' order.
    x : ndarray, shape (n_p,)
        Logarithms of the estimates.

    Returns
    -------
    sigma : dict of str to float
        Relative standard deviation of each estimate [1] (inf for one that
        does not move the outputs).
    identifiable : dict of str to bool
        The flags.
    warnings : list of str
        Non-identifiable parameters, bounds reached, rank deficiency.

    Examples
    --------
    >>> from nvhlib.identification.effects import FreeParameter
    >>> J = np.array([[1.0, 0.0], [0.0, 2.0], [1.0, 1.0]])
    >>> free = [FreeParameter(n, 1.0, 0.5, 2.0, "1") for n in ("a", "b")]
    >>> sig, ok, _ = identifiability(J, 1e-4, free, np.zeros(2))
    >>> ok
    {'a': True, 'b': True}
    """
    J = np.asarray(jacobian, float)
    N, n_p = J.shape
    s2 = 2 * cost / max(N - n_p, 1)
    cov = s2 * np.linalg.pinv(J.T @ J)
    sig = np.sqrt(np.clip(np.diag(cov), 0, None))
    col = np.linalg.norm(J, axis=0)
    still = col <= 1e-6 * max(col.max(initial=0.0), 1e-300)
    warnings, identifiable, sigma = [], {}, {}
    for p, xi, sg, flat in zip(free, x, sig, still, strict=True):
        ok = bool(sg < 0.5 and not flat)
        identifiable[p.name] = ok
        sigma[p.name] = float(np.inf if flat else sg)
        if not ok:
            warnings.append(
                f"{p.name}: not identifiable from this record (relative sigma {100 * sg:.0f} %); "
                "fix it at its nominal value or use a record that excites it"
            )
        if min(xi - math.log(p.lower), math.log(p.upper) - xi) < 1e-3:
            warnings.append(f"{p.name}: at its bound ({math.exp(xi):.4g} {p.unit})")
    sv = np.linalg.svd(J, compute_uv=False)
    if sv.size and sv[-1] < 1e-6 * sv[0]:
        warnings.append(
            "the Jacobian is rank deficient: some parameter combination is not identifiable"
        )
    return sigma, identifiable, warnings


def calibrate_multistart(problem, scan, keep=2, start=None, max_nfev=None):
    """Calibration from the best points of a coarse scan (for multi-modal costs).

    Effects such as lash, friction or a progressive spring make the cost
    multi-modal in their own parameters: from a single start the local
    search can stop far from the true value (and even worse than the model
    without the effect, which the scan's weak end contains).  The cost is
    evaluated on a grid over the ``scan`` parameters (three points per
    parameter, at 1/6, 1/2 and 5/6 of its log range, plus the starting
    value), the other free parameters held at their starting values and,
    when some of them start at a bound, a second time at their nominal
    values (a start calibrated without the effect may have pushed one to a
    bound to mimic the effect); the local search then runs from the
    starting point, from the ``keep - 1`` cheapest other grid points about
    it and from the cheapest grid point about the nominal values, and the
    best result is returned.

    Parameters
    ----------
    problem : Problem
        Model, record and free parameters (see :func:`build_problem`).
    scan : sequence of str
        Free parameters to scan (at most 3: the grid has ``4 ** len(scan)`` points,
        scanned about the start and about the nominal values).
    keep : int
        Local searches about the start (the first from the starting point);
        one more runs about the nominal values when the start has a
        parameter at a bound.
    start : dict, optional
        Starting values [SI] (default the problem's values).
    max_nfev : int, optional
        Budget of each local search (see :func:`calibrate`).

    Returns
    -------
    CalibrationResult
        The best local search; ``nfev`` counts the scan too.

    Raises
    ------
    ValueError
        For a scanned name that is not a free parameter, or more than 3.

    Examples
    --------
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> from nvhlib.identification.synthetic import make_record
    >>> sc = get_scenario("quarter_car")
    >>> rec = make_record(sc, time=2.0, noise=0.0, perturb=0.0, seed=1)
    >>> res = calibrate_multistart(build_problem(sc, rec), ["k_s"], keep=1)
    >>> round(res.estimates["k_s"] / sc.values["k_s"], 3)
    1.0
    """
    import itertools

    free = {p.name: p for p in problem.free}
    bad = [n for n in scan if n not in free]
    if bad or len(scan) > 3:
        raise ValueError(
            f"calibrate_multistart: scan needs at most 3 free parameters of {sorted(free)}, "
            f"got {list(scan)}"
        )
    base = dict(problem.values)
    base.update(start or {})
    axes = []
    for name in scan:
        p = free[name]
        span = math.log(p.upper / p.lower)
        axes.append([base[name]] + [p.lower * math.exp(f * span) for f in (1 / 6, 1 / 2, 5 / 6)])
    # the other free parameters at their starting values, and, if the start has some at
    # a bound (a start calibrated without the effect may have pushed them there to
    # mimic it), at their nominal ones
    at_bound = [
        n
        for n, p in free.items()
        if n not in scan and min(base[n] / p.lower, p.upper / base[n]) < 1.001
    ]
    nominal = dict(base)
    nominal.update({n: p.nominal for n, p in free.items() if n not in scan})
    bases = [base] + ([nominal] if at_bound else [])
    scored = [[] for _ in bases]
    for grid, origin in zip(scored, bases, strict=True):
        for point in itertools.product(*axes):
            trial = dict(origin)
            trial.update(dict(zip(scan, point, strict=True)))
            r = trial_residuals(problem, trial, [])
            cost = float(r @ r) if np.all(np.isfinite(r)) else np.inf
            grid.append((cost, len(grid), trial))
    # the starting point itself is always refined (so that the scan can only
    # improve on a single local search), then the cheapest other grid points about
    # it, and the cheapest one about the nominal values
    first, rest = scored[0][0], sorted(scored[0][1:], key=lambda item: item[:2])
    starts = [first, *rest[: max(0, keep - 1)]] + [
        min(g, key=lambda item: item[:2]) for g in scored[1:]
    ]
    best = None
    for _cost, _k, trial in starts:
        res = calibrate(problem, start={n: trial[n] for n in free}, max_nfev=max_nfev)
        if best is None or res.cost < best.cost:
            best = res
    best.nfev += sum(len(g) for g in scored)
    return best
