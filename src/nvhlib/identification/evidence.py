"""Evidence for a candidate effect, in words: where the starting model's residual sits.

The words a diagnosis prints next to its ranking: how much of the residual
energy lies around the events the effect would cause (torque sign changes
for lash, speed reversals for friction) or where the effect acts hardest (the
largest deflections of a progressive spring, the largest torques of a clutch
that may slip), where the residual spectrum peaks, which channel gains most,
and whether the residual looks white.

An event is followed for one period of the starting model's lowest natural
frequency (the mode an impact or a stick-slip change rings), and from a tenth
of that period before it: the windows follow the model, whatever the size of
the machine.  Sign changes are counted with hysteresis
(:data:`CROSSING_BAND`), so that a model signal rippling about zero changes
sign once, not once per ripple, and round-off cannot add or remove an event.
When the windows cover most of the record (:data:`MAX_COVER`), where the
residual sits cannot tell, and the words say so.
"""

import numpy as np

from nvhlib.identification.timescales import ringing_period

__all__ = [
    "CROSSING_BAND",
    "MAX_COVER",
    "channel_gains",
    "best_channel_gain",
    "best_channel",
    "noise_words",
    "sign_changes",
    "event_window",
    "evidence",
]

#: A sign change counts once the signal has left the band of this fraction of its
#: largest magnitude about zero on both sides [1].
CROSSING_BAND = 0.05
#: Event windows covering more of the record than this fraction tell nothing [1].
MAX_COVER = 0.8
#: Fraction of the record with the largest deflection or torque whose residual
#: share is reported [1] (its share if the residual were spread evenly).
LARGEST_FRACTION = 0.2


def channel_gains(base, cand):
    """Return the relative fall of each channel's held-out NRMSE against the starting model.

    Parameters
    ----------
    base, cand : dict of str to float
        Held-out NRMSE per channel of the starting model and of a candidate [1].

    Returns
    -------
    dict of str to float
        :math:`1 - e_{cand}/e_{base}` per channel with a non-zero base error [1].

    Examples
    --------
    >>> channel_gains({"a": 0.2, "b": 0.1}, {"a": 0.1, "b": 0.1})
    {'a': 0.5, 'b': 0.0}
    """
    return {ch: 1.0 - cand[ch] / base[ch] for ch in base if base[ch] > 0 and ch in cand}


def best_channel_gain(base, cand):
    """Return the largest relative fall of a channel's held-out NRMSE.

    Parameters
    ----------
    base, cand : dict of str to float
        Held-out NRMSE per channel of the starting model and of a candidate [1].

    Returns
    -------
    float
        The largest gain of :func:`channel_gains` [1] (0 without channels).

    Examples
    --------
    >>> best_channel_gain({"a": 0.2, "b": 0.1}, {"a": 0.1, "b": 0.1})
    0.5
    """
    return max(channel_gains(base, cand).values(), default=0.0)


def best_channel(base, cand):
    """Return the channel whose held-out NRMSE falls most.

    Parameters
    ----------
    base, cand : dict of str to float
        Held-out NRMSE per channel of the starting model and of a candidate [1].

    Returns
    -------
    str or None
        The channel (``None`` without channels).

    Examples
    --------
    >>> best_channel({"a": 0.2, "b": 0.1}, {"a": 0.1, "b": 0.1})
    'a'
    """
    gains = channel_gains(base, cand)
    return max(gains, key=gains.get) if gains else None


def noise_words(none):
    """Return the words of a verdict that claims nothing: how white the residual is.

    Parameters
    ----------
    none : nvhlib.identification.verdict.CandidateResult
        The starting model's result (``effect="none"``).

    Returns
    -------
    str
        One sentence with the mean residual whiteness [%].

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> noise_words(SimpleNamespace(residual_tests={"a": {"whiteness": 0.95}}))[-45:]
    'the 95 % band (95 % expected for white noise)'
    """
    tests = none.residual_tests
    white = np.mean([t["whiteness"] for t in tests.values()]) if tests else float("nan")
    return (
        f"no candidate improves the held-out error enough; residual whiteness "
        f"{100 * white:.0f} % of lags inside the 95 % band (95 % expected for white noise)"
    )


def sign_changes(signal, band=CROSSING_BAND):
    """Return the samples where a signal changes sign, counted with hysteresis.

    A change counts at the first sample beyond ``+b`` after the signal was
    last beyond ``-b`` (or the reverse), with :math:`b` = ``band`` times the
    signal's largest magnitude: ripples inside the band are not changes.

    Parameters
    ----------
    signal : ndarray, shape (N,)
        The signal (a torque, a twist, a relative speed), any unit.
    band : float
        Half-width of the band about zero, as a fraction of ``max |signal|`` [1].

    Returns
    -------
    ndarray of int, shape (n,)
        Sample indices of the changes, increasing.

    Examples
    --------
    >>> x = np.array([1.0, 0.01, -0.01, 0.01, -1.0, -0.5, 1.0])
    >>> sign_changes(x).tolist()  # the ripple about zero is not a change
    [4, 6]
    """
    x = np.asarray(signal, float)
    level = band * float(np.max(np.abs(x))) if x.size else 0.0
    side = np.where(x > level, 1, np.where(x < -level, -1, 0))
    beyond = np.nonzero(side)[0]
    flips = np.nonzero(side[beyond][1:] != side[beyond][:-1])[0] + 1
    return beyond[flips]


def event_window(natural_frequencies, duration):
    """Return how long before and after an event the residual is attributed to it.

    One period of the lowest natural frequency that rings within the record
    (:func:`~nvhlib.identification.timescales.ringing_period`) after the event, a
    tenth of it before (the event's own time is known only to a sample or two
    of the model's motion).

    Parameters
    ----------
    natural_frequencies : array_like, shape (m,)
        The starting model's damped natural frequencies [Hz].
    duration : float
        Length of the record [s].

    Returns
    -------
    before : float
        Time before the event [s].
    after : float
        Time after it [s]; a twentieth of the record when no mode rings within it.

    Examples
    --------
    >>> [round(w, 3) for w in event_window([0.0, 4.0, 11.0], duration=5.0)]
    [0.025, 0.25]
    """
    after = ringing_period(natural_frequencies, duration)
    return 0.1 * after, after


def evidence(cand, base_cmp, cand_cmp, scenario):
    """Return words on where the starting model's residual sits, for one candidate.

    Parameters
    ----------
    cand : nvhlib.identification.verdict.CandidateResult
        The candidate, scored.
    base_cmp, cand_cmp : nvhlib.identification.compare.Comparison
        The starting model and the candidate against the record.
    scenario : nvhlib.identification.scenarios.Scenario
        The scenario.

    Returns
    -------
    list of str
        Sentences: the residual energy near the events the effect would cause,
        where it acts hardest, or the residual spectrum's peak; the error
        change; the best channel.

    Examples
    --------
    See :func:`nvhlib.identification.diagnosis.diagnose`, which prints them.
    """
    energy = base_cmp.residual_energy()
    words = []
    if energy.sum() > 0:  # an exact starting model leaves no residual to place
        words += _where_words(cand, base_cmp, cand_cmp, energy)
    words.append(
        f"held-out error {cand.heldout_error:.4f} against "
        f"{cand.heldout_error / (1 - cand.improvement) if cand.improvement < 1 else 0:.4f}"
        f" ({100 * cand.improvement:+.0f} %), BIC change {cand.delta_bic:+.0f}"
    )
    base_ch = base_cmp.channel_errors()
    best = best_channel(base_ch, cand.channel_errors)
    if best is not None and len(base_ch) > 1:
        words.append(
            f"largest gain in channel {best}: held-out NRMSE {cand.channel_errors[best]:.4f} "
            f"against {base_ch[best]:.4f} "
            f"({100 * best_channel_gain(base_ch, cand.channel_errors):+.0f} %)"
        )
    return words


def _where_words(cand, base_cmp, cand_cmp, energy):
    """Where the starting model's residual sits, in the terms of the candidate's effect."""
    eff, site = cand.effect, cand.site
    twist = base_cmp.twists.get(site)
    if eff in ("gear_lash", "coulomb_friction") and twist is not None:
        return _event_words(eff, site, base_cmp, energy, twist)
    if eff in ("hooke_joint", "engine_mount_compliance", "tire_compliance"):
        return [_spectrum_words(cand, base_cmp, cand_cmp)]
    if eff in ("nonlinear_stiffness", "clutch_stick_slip") and twist is not None:
        what = "deflection" if eff == "nonlinear_stiffness" else "torque"
        return [_largest_words(energy, np.abs(twist[0]), f"{site} {what}")]
    return []


def _event_words(eff, site, base_cmp, energy, twist):
    """The residual share near the events of a lash (torque sign changes) or friction."""
    t = base_cmp.time
    d, dd = twist
    cross = sign_changes(d if eff == "gear_lash" else dd)
    if not cross.size:
        return []
    dt = t[1] - t[0]
    before, after = event_window(base_cmp.natural_frequencies, t.size / base_cmp.fs)
    near = np.zeros(t.size, bool)
    for c in cross:
        near[max(0, c - int(round(before / dt))) : c + int(round(after / dt)) + 1] = True
    what = {
        "gear_lash": f"sign changes of the {site} torque",
        "coulomb_friction": f"reversals of the {site} relative speed",
    }[eff]
    span = f"from {before:.3g} s before to {after:.3g} s after the {cross.size} {what}"
    if near.mean() > MAX_COVER:
        return [f"the windows {span} cover {100 * near.mean():.0f} % of the record: "
                "where the residual sits does not tell here"]  # fmt: skip
    share = energy[near].sum() / energy.sum()
    return [f"{100 * share:.0f} % of the residual energy lies {span} "
            f"({100 * near.mean():.0f} % of the record)"]  # fmt: skip


def _largest_words(energy, magnitude, what):
    """The residual share in the part of the record where ``magnitude`` is largest."""
    big = magnitude > np.quantile(magnitude, 1 - LARGEST_FRACTION)
    return (
        f"{100 * energy[big].sum() / energy.sum():.0f} % of the residual energy lies in "
        f"the {100 * LARGEST_FRACTION:.0f} % of the record with the largest {what}"
    )


def _spectrum_words(cand, base_cmp, cand_cmp):
    """Where the residual spectrum of the best channel peaks, beside the natural frequencies."""
    ch = best_channel(base_cmp.channel_errors(), cand.channel_errors) or next(
        iter(base_cmp.residual)
    )
    f, P = base_cmp.residual_psd(ch)
    fpk = f[np.argmax(P[1:]) + 1]
    return (
        f"residual spectrum of {ch} peaks at {fpk:.1f} Hz (model natural "
        f"frequencies {', '.join(f'{x:.1f}' for x in base_cmp.natural_frequencies[:4])}"
        f" Hz; with the effect: "
        f"{', '.join(f'{x:.1f}' for x in cand_cmp.natural_frequencies[:4])} Hz)"
    )
