"""Results of a diagnosis: candidate refits, the verdict, the ladder of added effects.

:class:`CandidateResult` is one candidate effect added and recalibrated,
:class:`Diagnosis` the ranking of all candidates against the starting
model with its verdict, :class:`Ladder` the effects added one by one while
the error falls (:mod:`nvhlib.identification.diagnosis` computes them).
An effect is claimed only when all of the criteria of
:mod:`nvhlib.identification.diagnosis` hold; :data:`BIC_MARGIN` is the
evidence the information criterion must show.

:class:`Assessment` says what holds, in one of four kinds (:data:`KINDS`):

* ``"nothing missing"``: nothing is claimed and the starting model's
  held-out residual is consistent with noise: its error at most
  :data:`NEAR_NOISE` times the estimated noise level
  (:meth:`nvhlib.identification.compare.Comparison.noise_errors`) and at
  least :data:`WHITE` of its autocorrelation lags inside the 95 % band;
* ``"explained"``: an effect is claimed and the model with it is
  consistent with noise;
* ``"partly explained"``: an effect is claimed, but the residual stays
  above the noise level or coloured;
* ``"no candidate explains it"``: nothing is claimed and the starting
  model's residual is not consistent with noise.
"""

from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "BIC_MARGIN",
    "NEAR_NOISE",
    "WHITE",
    "KINDS",
    "Assessment",
    "assess",
    "classify",
    "CandidateResult",
    "Diagnosis",
    "Ladder",
]

#: BIC decrease required to claim an effect (Kass & Raftery 1995: > 10 is very strong).
BIC_MARGIN = 10.0

#: Largest held-out error, in multiples of the estimated noise level, of a model whose
#: residual is "consistent with noise": 1.5 x noise leaves at most 1.1 x the noise's
#: RMS of structure (sqrt(1.5^2 - 1)), comparable with the noise itself.
NEAR_NOISE = 1.5

#: Smallest share of autocorrelation lags inside the 95 % band of a residual that is
#: "white": white noise puts 95 % there; over 20 lags the share scatters by about
#: 5 %, so 0.8 is three standard deviations below.
WHITE = 0.8

#: The verdict kinds, in the order of the module docstring.
KINDS = ("nothing missing", "explained", "partly explained", "no candidate explains it")


@dataclass(frozen=True)
class Assessment:
    """What a diagnosis (or a ladder) can say, with the numbers behind it.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    effects : tuple of tuple of str
        ``(effect, site)`` pairs that explain the record (empty unless the
        kind is ``"explained"`` or ``"partly explained"``).
    heldout_error : float
        Held-out error (mean NRMSE) of the model the verdict rests on: the
        starting model, or the one with the effects [1].
    baseline_error : float
        Held-out error of the starting model [1].
    noise_error : float
        Mean over the channels of the estimated noise level, as an NRMSE [1].
    whiteness : float
        Mean share of residual autocorrelation lags inside the 95 % band of
        the model the verdict rests on [1].
    baseline_whiteness : float
        The same for the starting model [1].
    """

    kind: str
    effects: tuple
    heldout_error: float
    baseline_error: float
    noise_error: float
    whiteness: float
    baseline_whiteness: float

    @property
    def ratio(self):
        """float : held-out error over the noise level [1]."""
        return self.heldout_error / self.noise_error if self.noise_error > 0 else float("inf")

    @property
    def baseline_ratio(self):
        """float : starting model's held-out error over the noise level [1]."""
        return self.baseline_error / self.noise_error if self.noise_error > 0 else float("inf")

    @property
    def text(self):
        """str : the verdict in one line, with its numbers."""
        names = " + ".join(f"{e} at {s}" for e, s in self.effects)
        noise = f"noise level {self.noise_error:.4f}"
        if self.kind == "nothing missing":
            return (
                f"nothing missing: the starting model's held-out error {self.baseline_error:.4f} "
                f"is {self.baseline_ratio:.2f} x the {noise} and its residual is white "
                f"({100 * self.baseline_whiteness:.0f} % of lags in the 95 % band)"
            )
        if self.kind == "explained":
            return (
                f"explained by {names}: held-out error {self.baseline_error:.4f} -> "
                f"{self.heldout_error:.4f} ({self.ratio:.2f} x the {noise}), residual white "
                f"({100 * self.whiteness:.0f} % of lags in the 95 % band)"
            )
        if self.kind == "partly explained":
            return (
                f"partly explained by {names}: held-out error {self.baseline_error:.4f} -> "
                f"{self.heldout_error:.4f}, still {self.ratio:.1f} x the {noise} "
                f"({100 * self.whiteness:.0f} % of lags in the 95 % band): something else "
                "is missing"
            )
        return (
            f"no candidate explains it: the starting model's held-out error "
            f"{self.baseline_error:.4f} is {self.baseline_ratio:.1f} x the {noise} "
            f"({100 * self.baseline_whiteness:.0f} % of lags in the 95 % band) and no "
            "candidate improves it enough"
        )

    def as_dict(self):
        """Return a JSON-ready form.

        Returns
        -------
        dict
            The kind, the effects, the text and every number behind them.
        """
        return {
            "kind": self.kind,
            "effects": [list(e) for e in self.effects],
            "text": self.text,
            "heldout_error": self.heldout_error,
            "baseline_error": self.baseline_error,
            "noise_error": self.noise_error,
            "ratio_to_noise": self.ratio,
            "baseline_ratio_to_noise": self.baseline_ratio,
            "whiteness": self.whiteness,
            "baseline_whiteness": self.baseline_whiteness,
            "near_noise": NEAR_NOISE,
            "white": WHITE,
        }


def assess(baseline, explaining, effects, noise):
    """Classify a diagnosis: which of :data:`KINDS` holds.

    Parameters
    ----------
    baseline : CandidateResult
        The starting model, calibrated and scored.
    explaining : CandidateResult or None
        The model with the claimed effects (``None`` when nothing is claimed).
    effects : sequence of tuple of str
        The claimed ``(effect, site)`` pairs.
    noise : float
        Estimated noise level, mean over the channels, as an NRMSE [1].

    Returns
    -------
    Assessment
        The kind and the numbers behind it.

    Examples
    --------
    >>> r = CandidateResult("none", "model", 0.021, 0, 0, {}, [], False, [],
    ...                     {"y": {"whiteness": 0.95}})
    >>> assess(r, None, [], 0.02).kind
    'nothing missing'
    >>> bad = CandidateResult("none", "model", 0.4, 0, 0, {}, [], False, [],
    ...                       {"y": {"whiteness": 0.1}})
    >>> assess(bad, None, [], 0.02).kind
    'no candidate explains it'
    """
    base_white = _whiteness(baseline)
    if explaining is None:
        return classify(baseline.heldout_error, base_white, noise)
    return classify(
        baseline.heldout_error,
        base_white,
        noise,
        effects,
        explaining.heldout_error,
        _whiteness(explaining),
    )


def classify(baseline_error, baseline_whiteness, noise, effects=(), error=None, white=None):
    """The :class:`Assessment` of given numbers (what :func:`assess` computes from results).

    Parameters
    ----------
    baseline_error : float
        Held-out error of the starting model [1].
    baseline_whiteness : float
        Its residual whiteness (share of lags inside the 95 % band) [1].
    noise : float
        Estimated noise level, as an NRMSE [1].
    effects : sequence of tuple of str
        Claimed ``(effect, site)`` pairs (empty: nothing claimed).
    error, white : float, optional
        Held-out error and whiteness of the model with the effects [1]
        (required with effects).

    Returns
    -------
    Assessment
        The kind and the numbers behind it.

    Examples
    --------
    >>> classify(0.6, 0.0, 0.01, [("coulomb_friction", "damper")], 0.5, 0.0).kind
    'partly explained'
    """
    if not effects:
        ok = _consistent(baseline_error, baseline_whiteness, noise)
        kind = "nothing missing" if ok else "no candidate explains it"
        error, white = baseline_error, baseline_whiteness
    else:
        kind = "explained" if _consistent(error, white, noise) else "partly explained"
    return Assessment(
        kind,
        tuple(tuple(e) for e in effects),
        float(error),
        float(baseline_error),
        float(noise),
        float(white),
        float(baseline_whiteness),
    )


def _whiteness(result):
    tests = result.residual_tests
    return float(np.mean([t["whiteness"] for t in tests.values()])) if tests else float("nan")


def _consistent(error, whiteness, noise):
    return bool(error <= NEAR_NOISE * noise and whiteness >= WHITE)


@dataclass
class CandidateResult:
    """One candidate effect, added and recalibrated.

    Attributes
    ----------
    effect, site : str
    heldout_error : float
        Mean NRMSE on the held-out window [1].
    improvement : float
        ``1 - heldout_error / baseline heldout_error`` [1].
    delta_bic : float
        BIC change against the starting model (negative is better).
    parameters : dict of str to dict
        Fitted effect and free parameters: value, sigma (relative), unit,
        identifiable.
    evidence : list of str
        What in the residual points to the effect, in words.
    claimed : bool
    warnings : list of str
    residual_tests : dict
    bic : float
        Bayesian information criterion of the calibration.
    values : dict of str to float
        Every symbol's value after calibration [SI].
    channel_errors : dict of str to float
        Held-out NRMSE of each output channel [1].
    """

    effect: str
    site: str
    heldout_error: float
    improvement: float
    delta_bic: float
    parameters: dict
    evidence: list
    claimed: bool
    warnings: list
    residual_tests: dict
    bic: float = 0.0
    values: dict = field(default_factory=dict)
    channel_errors: dict = field(default_factory=dict)

    def as_dict(self):
        """Return a JSON-ready form.

        Returns
        -------
        dict
            Plain values only.
        """
        return {
            "effect": self.effect,
            "site": self.site,
            "heldout_error": self.heldout_error,
            "improvement": self.improvement,
            "delta_bic": self.delta_bic,
            "claimed": self.claimed,
            "evidence": self.evidence,
            "parameters": self.parameters,
            "warnings": self.warnings,
            "residual_tests": self.residual_tests,
            "channel_errors": self.channel_errors,
        }


@dataclass
class Diagnosis:
    """Result of :func:`nvhlib.identification.diagnosis.diagnose`.

    Parameters
    ----------
    scenario : str
        Scenario name.
    base_effects : list of tuple of str
        Effects already in the starting model.
    baseline : CandidateResult
        The starting model, calibrated (``effect="none"``).
    candidates : list of CandidateResult
        Ranked by held-out error, best first.
    verdict : list of str
        Claimed effects (at most the best one), empty when nothing is missing.
    threshold : float
        Relative fall of a channel's held-out NRMSE required to claim [1].
    comparison : nvhlib.identification.compare.Comparison, optional
        The calibrated starting model against the record.
    best_comparison : nvhlib.identification.compare.Comparison, optional
        The best-ranked candidate against the record.
    assessment : Assessment, optional
        What holds (:data:`KINDS`), with the numbers behind it.
    method : str
        The comparison used: ``"output-error"`` (the model simulated from the
        record's inputs, compared on its outputs).
    method_reason : str
        Why that comparison suits the record.
    """

    scenario: str
    base_effects: list
    baseline: CandidateResult
    candidates: list
    verdict: list
    threshold: float
    comparison: object = None
    best_comparison: object = None
    assessment: object = None
    method: str = "output-error"
    method_reason: str = ""

    @property
    def kind(self):
        """str : the verdict kind (one of :data:`KINDS`)."""
        return self.assessment.kind if self.assessment else ""

    @property
    def best(self):
        """CandidateResult : the best-ranked candidate."""
        return self.candidates[0]

    def plot(self, ax=None):
        """Plot the candidate ranking (:func:`nvhlib.viz.diagnosis_plots.plot_candidates`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on.

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        from nvhlib.viz.diagnosis_plots import plot_candidates

        return plot_candidates(self, ax=ax)

    def as_dict(self):
        """Return a JSON-ready form.

        Returns
        -------
        dict
            Plain values only.
        """
        return {
            "scenario": self.scenario,
            "base_effects": [list(e) for e in self.base_effects],
            "baseline": {
                "heldout_error": self.baseline.heldout_error,
                "metrics": self.comparison.metrics() if self.comparison else {},
                "parameters": self.baseline.parameters,
                "warnings": self.baseline.warnings,
                "residual_tests": self.baseline.residual_tests,
            },
            "candidates": [c.as_dict() for c in self.candidates],
            "verdict": list(self.verdict),
            "verdict_kind": self.kind,
            "assessment": self.assessment.as_dict() if self.assessment else None,
            "threshold": self.threshold,
            "comparison": {"method": self.method, "why": self.method_reason},
        }

    def __str__(self):
        lines = [
            f"scenario {self.scenario}; starting model: "
            f"{' + '.join(e for e, _ in self.base_effects) or 'as built'}",
            f"comparison: {self.method}"
            + (f" ({self.method_reason})" if self.method_reason else ""),
            f"baseline held-out NRMSE {self.baseline.heldout_error:.4f}",
            f"{'rank':<5}{'effect':<26}{'site':<16}{'held-out':>9}{'gain':>8}{'dBIC':>10}  claim",
        ]
        for i, c in enumerate(self.candidates, 1):
            lines.append(
                f"{i:<5}{c.effect:<26}{c.site:<16}{c.heldout_error:9.4f}"
                f"{100 * c.improvement:7.1f}%{c.delta_bic:10.1f}  "
                f"{'YES' if c.claimed else '-'}"
            )
        for c in self.candidates[:1]:
            for line in c.evidence:
                lines.append(f"  evidence ({c.effect}): {line}")
        lines.append(
            "verdict: "
            + (self.assessment.text if self.assessment else ", ".join(self.verdict) or "-")
        )
        return "\n".join(lines)


@dataclass
class Ladder:
    """Result of :func:`~nvhlib.identification.diagnosis.ladder`: effects added one by one.

    Attributes
    ----------
    steps : list of Diagnosis
        The diagnosis at each step (the last claims nothing, or candidates ran out).
    effects : list of tuple of str
        Effects added, in order.
    errors : list of float
        Held-out error of the starting model and after each added effect.
    """

    steps: list
    effects: list
    errors: list

    @property
    def verdict(self):
        """list of str : the effects found (names)."""
        return [e for e, _s in self.effects]

    @property
    def assessment(self):
        """Assessment : what holds after the ladder, against the starting model.

        The model the verdict rests on is the one with every added effect:
        the last step's starting model, or its best candidate when the
        ladder stopped at ``max_steps`` with a claim still standing.  The
        noise level is the lowest any step estimated.
        """
        noise = min(
            (d.assessment.noise_error for d in self.steps if d.assessment), default=float("nan")
        )
        last = self.steps[-1]
        final = last.best if last.verdict else last.baseline
        return assess(self.steps[0].baseline, final if self.effects else None, self.effects, noise)

    @property
    def kind(self):
        """str : the verdict kind after the ladder (one of :data:`KINDS`)."""
        return self.assessment.kind

    def as_dict(self):
        """Return a JSON-ready form.

        Returns
        -------
        dict
            Plain values only.
        """
        return {
            "effects": [list(e) for e in self.effects],
            "errors": self.errors,
            "verdict": self.verdict,
            "verdict_kind": self.kind,
            "assessment": self.assessment.as_dict(),
        }

    def plot(self, ax=None):
        """Plot the held-out error against ladder step ("watch the error fall").

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on.

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        from nvhlib.viz.diagnosis_plots import plot_ladder

        return plot_ladder(self, ax=ax)
