"""Which physical effect does the model lack?  Candidate refits, verdict and ladder.

:func:`diagnose` calibrates the starting model (the scenario's, with any
effects already accepted) on the leading part of a record, then, for every
candidate effect that applies, adds it, recalibrates the free parameters
and the effect's, and scores the result on the **held-out** rest of the
record, which no fit has seen.  Candidates are ranked by held-out error.

The verdict claims an effect only when all of

* the held-out NRMSE of at least one output channel falls by more than
  ``threshold`` (default 10 %) relative to the starting model (an effect
  often shows in one sensor only: an angled propeller shaft in the body
  acceleration, a tyre's slip in the wheel speed; averaged over the
  channels it would be diluted),
* the held-out error (mean NRMSE over the output channels) falls, so that
  no channel pays for another, and
* the Bayesian information criterion on the training window,
  :math:`\\mathrm{BIC} = N\\ln(\\lVert r\\rVert^2/N) + n_p\\ln N`, falls by more
  than 10 ("very strong" evidence on the Kass-Raftery scale);

and the verdict says what holds (:class:`~nvhlib.identification.verdict.Assessment`):
"explained by" an effect (its model consistent with the estimated noise),
"partly explained by" (the error falls but stays above the noise), "nothing
missing" (the starting model consistent with noise) or "no candidate
explains it".  :func:`ladder` adds the best
claimed effect and diagnoses again until nothing more is claimed.

Candidate refits run in parallel through :func:`nvhlib.sweep.sweep` (local
processes, or Dask when configured).
"""

import pickle

from nvhlib.identification.effects import get_effect
from nvhlib.identification.evidence import best_channel_gain, evidence, noise_words
from nvhlib.identification.refit import MIN_HELDOUT_SAMPLES, base_model, check_heldout, refit
from nvhlib.identification.residuals import noise_level
from nvhlib.identification.signatures import effect_table, signature
from nvhlib.identification.verdict import BIC_MARGIN, CandidateResult, Diagnosis, Ladder, assess

__all__ = [
    "MIN_HELDOUT_SAMPLES",
    "CandidateResult",
    "Diagnosis",
    "Ladder",
    "diagnose",
    "diagnose_many",
    "ladder",
    "signature",
    "effect_table",
]


def diagnose(
    scenario,
    measurement,
    base_effects=(),
    candidates=None,
    train_fraction=0.6,
    threshold=0.1,
    processes=None,
    progress=True,
    start=None,
):
    """Rank candidate effects by held-out error and say which, if any, is missing.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
        Model, channels, free parameters and candidate list.
    measurement : nvhlib.identification.measurement.Measurement
    base_effects : sequence of tuple of str
        ``(effect, site)`` pairs already accepted (the ladder passes them).
    candidates : sequence of tuple of str, optional
        Candidates to try (default the scenario's, minus ``base_effects`` and
        any whose site an accepted effect has replaced).
    train_fraction : float
        Leading fraction of the record used for calibration; the rest scores.
    threshold : float
        Relative fall of one channel's held-out NRMSE required to claim an
        effect [1] (with a falling mean NRMSE and BIC; see the module docstring).
    processes : int, optional
        Worker processes for the candidate refits (``1`` runs serially).
    progress : bool
        Progress bar (tqdm) over the refits.
    start : dict, optional
        Starting parameter values [SI].

    Returns
    -------
    Diagnosis
    """
    job = {
        "scenario": scenario,
        "measurement": measurement,
        "base_effects": base_effects,
        "candidates": candidates,
        "train_fraction": train_fraction,
        "threshold": threshold,
        "start": start,
    }
    return diagnose_many([job], processes=processes, progress=progress)[0]


def diagnose_many(jobs, processes=None, progress=True):
    """Several diagnoses, with all their candidate refits in one parallel sweep.

    The same as ``[diagnose(**job) for job in jobs]``, but the starting-model
    calibrations of all jobs run in one sweep and then all candidate refits
    in a second one, so that the workers stay busy (a single diagnosis
    leaves workers idle while its baseline calibrates and at the end of
    its candidate list).

    Parameters
    ----------
    jobs : list of dict
        Keyword arguments of :func:`diagnose` (``scenario`` and
        ``measurement`` required; ``base_effects``, ``candidates``,
        ``train_fraction``, ``threshold``, ``start`` optional).
    processes : int, optional
        Worker processes (``1`` runs serially).
    progress : bool
        Progress bar over the refits.

    Returns
    -------
    list of Diagnosis
        In the order of ``jobs``.

    Raises
    ------
    ValueError
        For a job without scenario or measurement, with an unknown key, or
        whose ``train_fraction`` leaves fewer than :data:`MIN_HELDOUT_SAMPLES`
        samples held out; for ``processes`` that is not a positive integer.

    Examples
    --------
    >>> from nvhlib.identification.scenarios import get_scenario
    >>> from nvhlib.identification.synthetic import make_record
    >>> sc = get_scenario("quarter_car")
    >>> recs = [make_record(sc, time=2.0, seed=s) for s in (1, 2)]
    >>> ds = diagnose_many(
    ...     [{"scenario": sc, "measurement": r, "candidates": []} for r in recs],
    ...     processes=1,
    ...     progress=False,
    ... )
    >>> [d.verdict for d in ds]
    [[], []]
    """
    _check_processes(processes)
    norm = [_normalise(k, job) for k, job in enumerate(jobs)]
    base_tasks = [
        _task(
            j["scenario"],
            j["measurement"],
            j["base_effects"],
            None,
            j["train_fraction"],
            j["start"],
        )
        for j in norm
    ]
    bases = _run(base_tasks, 1 if len(base_tasks) == 1 else processes, progress)
    tasks, owner = [], []
    for k, (j, base) in enumerate(zip(norm, bases, strict=True)):
        for c in j["candidates"]:
            tasks.append(
                _task(
                    j["scenario"],
                    j["measurement"],
                    j["base_effects"],
                    c,
                    j["train_fraction"],
                    base.values,
                )
            )
            owner.append(k)
    results = _run(tasks, processes, progress)
    per_job = [[] for _ in norm]
    for k, r in zip(owner, results, strict=True):
        per_job[k].append(r)
    return [_assemble(j, base, rs) for j, base, rs in zip(norm, bases, per_job, strict=True)]


def ladder(
    scenario,
    measurement,
    max_steps=4,
    train_fraction=0.6,
    threshold=0.1,
    processes=None,
    progress=True,
    first=None,
):
    """Add the best claimed effect, diagnose again, until nothing more is claimed.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
    measurement : nvhlib.identification.measurement.Measurement
    max_steps : int
        Largest number of effects to add.
    train_fraction, threshold, processes, progress
        As for :func:`diagnose`.
    first : Diagnosis, optional
        The diagnosis of the starting model on this record, if already
        computed with the same settings (it is step 0 and is not repeated).

    Returns
    -------
    Ladder
    """
    effects, steps, start = [], [], None
    errors = []
    for step in range(max_steps + 1):
        if step == 0 and first is not None:
            if first.base_effects:
                raise ValueError(
                    "ladder: 'first' must diagnose the starting model (no base effects)"
                )
            d = first
        else:
            d = diagnose(
                scenario,
                measurement,
                effects,
                train_fraction=train_fraction,
                threshold=threshold,
                processes=processes,
                progress=progress,
                start=start,
            )
        steps.append(d)
        if not errors:
            errors.append(d.baseline.heldout_error)
        if not d.verdict:
            break
        best = d.best
        effects.append((best.effect, best.site))
        errors.append(best.heldout_error)
        start = best.values
    return Ladder(steps, effects, errors)


# -- private helpers ---------------------------------------------------------
#: Why simulating the record's outputs from its inputs is fair (without, with a speed).
_OUTPUT_ERROR_WHY = (
    "the model simulated from the record's inputs, compared on its outputs",
    "the rigid-body rotation starts at the measured speed, and speed and acceleration "
    "channels integrate no drift; a drive axis whose measured position would drift "
    "needs the equation-error diagnose_motion",
)
_JOB_KEYS = set(
    "scenario measurement base_effects candidates train_fraction threshold start".split()
)


def _normalise(k, job):
    """A job of :func:`diagnose_many` with defaults filled in and its candidates listed."""
    bad = sorted(set(job) - _JOB_KEYS)
    if bad or "scenario" not in job or "measurement" not in job:
        raise ValueError(
            f"diagnose_many: job {k} needs 'scenario' and 'measurement' and may have "
            f"{sorted(_JOB_KEYS - {'scenario', 'measurement'})}; unknown keys {bad}"
        )
    j = {"base_effects": (), "candidates": None, "train_fraction": 0.6, "threshold": 0.1}
    j.update(job)
    j["start"] = job.get("start")
    check_heldout(j["measurement"], j["train_fraction"])
    j["base_effects"] = [tuple(e) for e in j["base_effects"]]
    sc = j["scenario"]
    cands = j["candidates"]
    if cands is None:
        cands = [c for c in sc.candidates if c[0] != "none"]
    j["candidates"] = [
        tuple(c)
        for c in cands
        if tuple(c) not in j["base_effects"] and _applies(sc, j["base_effects"], c)
    ]
    return j


def _assemble(job, base, results):
    """Rank the refits of one diagnosis against its starting model."""
    scenario, threshold = job["scenario"], job["threshold"]
    base_effects = job["base_effects"]
    b = base.result
    b_err, b_bic = b.heldout_error, b.bic
    none = CandidateResult(
        "none",
        "model",
        b_err,
        0.0,
        0.0,
        b.parameters,
        ["the starting model, calibrated"],
        False,
        b.warnings,
        b.residual_tests,
        b_bic,
        b.values,
        b.channel_errors,
    )
    ranked = [none]
    for r in results:
        c = r.result
        c.improvement = 1.0 - c.heldout_error / b_err if b_err > 0 else 0.0
        c.delta_bic = c.bic - b_bic
        c.claimed = bool(
            best_channel_gain(b.channel_errors, c.channel_errors) > threshold
            and c.improvement > 0
            and c.delta_bic < -BIC_MARGIN
        )
        c.evidence = evidence(c, base.comparison, r.comparison, scenario) + c.evidence
        ranked.append(c)
    if not any(c.claimed for c in ranked):
        none.evidence = [noise_words(none)]
    ranked.sort(key=lambda c: c.heldout_error)
    verdict = [ranked[0].effect] if ranked[0].claimed else []
    best_cmp = None
    for r in results:
        if r.result is ranked[0]:
            best_cmp = r.comparison
    noise = noise_level([base.comparison] + [r.comparison for r in results])
    claimed = ranked[0] if ranked[0].claimed else None
    effects = [(claimed.effect, claimed.site)] if claimed else []
    assessment = assess(none, claimed, effects, noise)
    return Diagnosis(
        scenario.name,
        base_effects,
        none,
        ranked,
        verdict,
        threshold,
        base.comparison,
        best_cmp or base.comparison,
        assessment,
        "output-error",
        _OUTPUT_ERROR_WHY[scenario.speed is not None],
    )


def _task(scenario, measurement, base, candidate, train_fraction, start):
    return {
        "scenario": scenario,
        "measurement": measurement,
        "base_effects": list(base),
        "candidate": candidate,
        "train_fraction": train_fraction,
        "start": start,
    }


def _applies(scenario, base_effects, candidate):
    effect, site = candidate
    return site in get_effect(effect).sites(base_model(scenario, base_effects))


def _refit(task):
    """One refit of a task made by :func:`_task` (top level: runs in worker processes)."""
    return refit(**task)


def _check_processes(processes):
    if processes is not None and (
        isinstance(processes, bool) or not isinstance(processes, int) or processes < 1
    ):
        raise ValueError(f"processes must be a positive integer, got {processes!r}")


def _run(tasks, processes, progress):
    _check_processes(processes)
    if not tasks:
        return []
    from nvhlib.sweep import sweep

    if processes == 1 or not _picklable(tasks[0]):
        # one process asked for, or a scenario defined in a notebook: run here
        if progress:
            from tqdm.auto import tqdm

            tasks = tqdm(tasks, desc="candidate refits")
        return [_refit(t) for t in tasks]
    return sweep(
        _refit,
        tasks,
        processes=processes,
        progress=progress,
        desc="candidate refits",
        chunksize=1,
    )


def _picklable(task):
    """Whether a task can go to a worker process (its scenario's functions importable)."""
    try:
        pickle.dumps(task)
    except Exception:  # pickling errors come in several types
        return False
    return True
