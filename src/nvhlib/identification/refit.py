"""One model variant calibrated on a record and scored on its held-out part.

A refit is the unit of work of a diagnosis (:mod:`nvhlib.identification.diagnosis`
runs one for the starting model and one per candidate effect, in parallel): the
scenario's model, with the effects already accepted and at most one candidate
added, is calibrated on the leading ``train_fraction`` of the record and scored
on the rest, which the fit has not seen.  A candidate's own parameters make the
cost multi-modal, so they are scanned first
(:func:`~nvhlib.identification.calibration.calibrate_multistart`).

The training window's Bayesian information criterion,
:math:`\\mathrm{BIC} = N\\ln(2 J / N) + n_p\\ln N` with :math:`J` the
calibration's cost (half the sum of squared normalised residuals) over
:math:`N` samples and :math:`n_p` free parameters, is what the diagnosis
compares between variants.
"""

import math
from dataclasses import dataclass

from nvhlib.identification.calibration import build_problem, calibrate, calibrate_multistart
from nvhlib.identification.compare import Comparison, compare
from nvhlib.identification.effects import get_effect
from nvhlib.identification.verdict import CandidateResult

__all__ = ["MIN_HELDOUT_SAMPLES", "Refit", "base_model", "check_heldout", "refit"]

#: Fewest samples the held-out part of a record may have.  The relative standard
#: error of an RMS over n independent samples is about 1/sqrt(2n): 7 % at n = 100,
#: close to the 10 % fall of one channel's NRMSE that a claim needs (residual
#: samples are correlated, so 100 is a floor, not a guarantee).
MIN_HELDOUT_SAMPLES = 100


@dataclass(frozen=True)
class Refit:
    """One calibrated model variant, scored.

    Attributes
    ----------
    result : CandidateResult
        Held-out error, BIC, fitted parameters with their sigmas, evidence.
    values : dict of str to float
        Every model parameter after the calibration [SI].
    comparison : Comparison
        Model against record on the held-out part (residuals, channel errors).
    """

    result: CandidateResult
    values: dict
    comparison: Comparison


def refit(scenario, measurement, candidate=None, base_effects=(), start=None, train_fraction=0.6):
    """Calibrate the scenario's model, with effects added, and score it on held-out data.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
        Model, channels, free parameters.
    measurement : nvhlib.identification.measurement.Measurement
        The record.
    candidate : tuple of str, optional
        ``(effect, site)`` added on top of ``base_effects``; ``None`` refits the
        starting model.
    base_effects : sequence of tuple of str
        ``(effect, site)`` pairs already accepted.
    start : dict of str to float, optional
        Starting parameter values [SI] (default the nominal ones); a diagnosis
        starts every candidate from the calibrated starting model.
    train_fraction : float
        Leading fraction of the record used for calibration [1].

    Returns
    -------
    Refit
        The scored variant (``result.effect`` is ``"none"`` for the starting model).

    Raises
    ------
    ValueError
        For a ``train_fraction`` that leaves fewer than :data:`MIN_HELDOUT_SAMPLES`
        held-out samples, or an effect that does not apply at its site.

    Examples
    --------
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> from nvhlib.identification.synthetic import make_record
    >>> sc = get_scenario("quarter_car")
    >>> rec = make_record(sc, time=2.0, noise=0.0, perturb=0.0, seed=1)
    >>> r = refit(sc, rec)
    >>> (r.result.effect, round(r.values["k_s"] / sc.values["k_s"], 3))
    ('none', 1.0)
    """
    check_heldout(measurement, train_fraction)
    effects = [tuple(e) for e in base_effects] + ([tuple(candidate)] if candidate else [])
    problem = build_problem(
        scenario, measurement, effects, parameters=start, train_fraction=train_fraction
    )
    eff, site = candidate or ("none", "model")
    names = []
    if candidate:
        names = [p.name for p in get_effect(eff).apply(base_model(scenario, base_effects), site)[1]]
    # an effect's own parameters make the cost multi-modal: scan them first
    cal = calibrate_multistart(problem, names[:3]) if names else calibrate(problem)
    problem.values = cal.values
    cmp_ = compare(problem)
    N = cal.n_samples
    bic = N * math.log(max(2 * cal.cost, 1e-300) / N) + len(cal.free) * math.log(N)
    params = {}
    for p in cal.free:
        v, unit = p.shown(cal.estimates[p.name])
        params[p.name] = {
            "value": v,
            "unit": unit,
            "sigma_relative": cal.sigma[p.name],
            "identifiable": cal.identifiable[p.name],
            "value_si": cal.estimates[p.name],
        }
    fitted = [
        f"{n} = {params[n]['value']:.3g} +- "
        f"{params[n]['value'] * params[n]['sigma_relative']:.2g} {params[n]['unit']}"
        for n in names
    ]
    evidence = [f"explained by {eff} at {site} with " + ", ".join(fitted)] if fitted else []
    result = CandidateResult(
        eff,
        site,
        cmp_.error(),
        0.0,
        0.0,
        params,
        evidence,
        False,
        cal.warnings,
        cmp_.residual_tests(),
        bic,
        cal.values,
        cmp_.channel_errors(),
    )
    return Refit(result, cal.values, cmp_)


def check_heldout(measurement, train_fraction):
    """Refuse a train fraction that leaves too short a held-out part to score.

    Parameters
    ----------
    measurement : nvhlib.identification.measurement.Measurement
        The record.
    train_fraction : float
        Leading fraction used for calibration [1], in (0.2, 1).

    Raises
    ------
    ValueError
        Naming the fraction, the held-out samples it leaves and the largest
        fraction the record allows.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> record = SimpleNamespace(time=range(400))
    >>> check_heldout(record, 0.6)  # 160 samples held out: accepted
    >>> try:
    ...     check_heldout(record, 0.9)
    ... except ValueError as err:
    ...     print(str(err).split("; ")[0])
    train_fraction 0.9 of a 400-sample record leaves 40 held-out samples
    """
    if isinstance(train_fraction, bool) or not isinstance(train_fraction, (int, float)):
        raise ValueError(f"train_fraction must be a number in (0.2, 1), got {train_fraction!r}")
    n = len(measurement.time)
    held = n - int(round(train_fraction * n))
    if not 0.2 < train_fraction < 1.0 or held < MIN_HELDOUT_SAMPLES:
        most = (n - MIN_HELDOUT_SAMPLES) / n
        advice = (
            f"use train_fraction <= {math.floor(most * 1000) / 1000:g}"
            if most > 0.2
            else f"the record needs more than {math.ceil(MIN_HELDOUT_SAMPLES / 0.8)} samples"
        )
        raise ValueError(
            f"train_fraction {train_fraction:g} of a {n}-sample record leaves {held} held-out "
            f"samples; scoring needs at least {MIN_HELDOUT_SAMPLES} that no fit has seen "
            f"({advice})"
        )


def base_model(scenario, base_effects):
    """The scenario's model with the accepted effects added.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
        The scenario.
    base_effects : sequence of tuple of str
        ``(effect, site)`` pairs, applied in order.

    Returns
    -------
    nvhlib.core.model.Model
        A new model (the scenario's is not changed).

    Examples
    --------
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> sc = get_scenario("tipin_shuffle")
    >>> m = base_model(sc, [("gear_lash", "driveshaft")])
    >>> len(m.extra_elements) > len(sc.model().extra_elements)
    True
    """
    model = scenario.model()
    for effect, site in base_effects:
        model = get_effect(effect).apply(model, site)[0]
    return model
