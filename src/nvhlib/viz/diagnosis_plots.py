"""Figures of the model-versus-measurement diagnosis.

Every function takes ``ax=`` (a Matplotlib axes, or an array of axes for the
multi-panel figures) and returns it; ``None`` creates a new figure.  The
result objects call them: :meth:`nvhlib.identification.compare.Comparison.plot`,
:meth:`nvhlib.identification.diagnosis.Diagnosis.plot` and
:meth:`nvhlib.identification.diagnosis.Ladder.plot`.

Figures
-------
:func:`plot_overlay`
    Measured and simulated channels, with the residual in a panel below.
:func:`plot_residual_psd`
    Welch PSD of the residual with the model's damped natural frequencies.
:func:`plot_residual_windows`
    Share of the residual energy per time window (*when* is the model wrong).
:func:`plot_restoring`
    Restoring-force view: residual against the twist and the twist rate of
    each connection.  A flat band around zero twist means lash, a jump at
    zero relative speed means dry friction, a curved cloud a non-linear
    stiffness.
:func:`plot_ladder`
    Held-out error against ladder step ("watch the error fall").
:func:`plot_candidates`
    Held-out error of every candidate, claimed ones highlighted.
:func:`plot_confusion`
    Confusion matrix of a robustness study (hidden against claimed effect).
:func:`plot_signature`
    The three views of one residual on one figure (time, spectrum,
    restoring force against one connection), for the effect pages.
"""

import numpy as np

__all__ = [
    "plot_overlay",
    "plot_residual_psd",
    "plot_residual_windows",
    "plot_restoring",
    "plot_ladder",
    "plot_candidates",
    "plot_signature",
    "plot_confusion",
]


def plot_overlay(comparison, channels=None, ax=None):
    """Measured and simulated channels over time, residual panel below each.

    Parameters
    ----------
    comparison : nvhlib.identification.compare.Comparison
    channels : list of str, optional
        Output channels (default all).
    ax : ndarray of matplotlib.axes.Axes, shape (2, n_channels), optional
        Top row: overlay; bottom row: residual.  New figure if ``None``.

    Returns
    -------
    ndarray of matplotlib.axes.Axes, shape (2, n_channels)

    Examples
    --------
    >>> from nvhlib.identification.diagnosis import signature
    >>> axes = plot_overlay(signature("nonlinear_stiffness", "quarter_car", time=1.0))
    >>> axes.shape
    (2, 2)
    """
    channels = list(comparison.measured) if channels is None else list(channels)
    ax = _pairs(ax, len(channels), pair_height=260, ratios=(3, 2))
    t = comparison.time
    w = comparison.window
    for j, ch in enumerate(channels):
        unit = comparison.units.get(ch, "")
        top, bottom = ax[0, j], ax[1, j]
        top.plot(t, comparison.measured[ch], lw=0.8, color="0.35", label="measured")
        top.plot(t, comparison.simulated[ch], lw=1.0, color="C0", label="model")
        top.set_ylabel(f"{ch} [{unit}]")
        top.set_title(f"{ch}: {comparison.label}", fontsize=9)
        e = comparison.residual[ch]
        bottom.plot(t, e, lw=0.7, color="C3")
        bottom.set_ylabel(f"residual [{unit}]")
        bottom.set_xlabel("time [s]")
        if w.start:
            for a in (top, bottom):
                a.axvline(t[w.start], color="k", lw=0.8, ls="--")
            top.annotate(
                "held out",
                (t[w.start], 1.0),
                xycoords=("data", "axes fraction"),
                xytext=(3, -10),
                textcoords="offset points",
                fontsize=8,
            )
        top.legend(fontsize=8, loc="lower right")
    return ax


def plot_residual_psd(comparison, channel=None, ax=None, nperseg=256):
    """Residual PSD of one channel with the model's natural frequencies marked.

    Parameters
    ----------
    comparison : nvhlib.identification.compare.Comparison
    channel : str, optional
        Output channel (default the first).
    ax : matplotlib.axes.Axes, optional
    nperseg : int
        Welch segment length [samples].

    Returns
    -------
    matplotlib.axes.Axes
    """
    from nvhlib.viz.plotting import new_axes

    ax = new_axes() if ax is None else ax
    ch = next(iter(comparison.measured)) if channel is None else channel
    f, P = comparison.residual_psd(ch, nperseg=nperseg)
    unit = comparison.units.get(ch, "")
    ax.semilogy(f[1:], P[1:], color="C3", lw=1.0, label=f"residual of {ch}")
    for i, fn in enumerate(comparison.natural_frequencies):
        if fn < f[-1]:
            ax.axvline(
                fn, color="C0", lw=0.8, ls=":", label="model natural frequency" if i == 0 else None
            )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"PSD [({unit})$^2$/Hz]")
    ax.set_title(f"residual spectrum, {comparison.label}", fontsize=9)
    ax.legend(fontsize=8)
    return ax


def plot_residual_windows(comparison, length=None, ax=None):
    """Share of the residual energy in consecutive time windows.

    Parameters
    ----------
    comparison : nvhlib.identification.compare.Comparison
    length : float, optional
        Window length [s]; default a period of the model's lowest mode
        (:meth:`~nvhlib.identification.compare.Comparison.ringing_period`).
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    from nvhlib.viz.plotting import new_axes

    ax = new_axes() if ax is None else ax
    length = comparison.ringing_period() if length is None else length
    starts, share = comparison.windows(length)
    ax.bar(starts, 100 * share, width=length, align="edge", color="C3", alpha=0.8)
    ax.axhline(100 / max(share.size, 1), color="k", lw=0.8, ls="--", label="uniform share")
    ax.set_xlabel("window start [s]")
    ax.set_ylabel(f"residual energy per {1e3 * length:.0f} ms [%]")
    ax.set_title(f"when is the model wrong? {comparison.label}", fontsize=9)
    ax.legend(fontsize=8)
    return ax


def plot_restoring(comparison, channel=None, connections=None, ax=None):
    """Restoring-force view: residual against twist and twist rate of each connection.

    Parameters
    ----------
    comparison : nvhlib.identification.compare.Comparison
    channel : str, optional
        Output channel whose residual is shown (default the first).
    connections : list of str, optional
        Connections (default all in ``comparison.twists``).
    ax : ndarray of matplotlib.axes.Axes, shape (2, n_connections), optional
        Top row against the twist, bottom row against the twist rate.

    Returns
    -------
    ndarray of matplotlib.axes.Axes, shape (2, n_connections)

    Notes
    -----
    A missing force :math:`\\phi(\\delta, \\dot\\delta)` in a connection shows
    in the residual as a function of that connection's twist :math:`\\delta`
    and twist rate :math:`\\dot\\delta`: a flat band around
    :math:`\\delta = 0` (lash), a step at :math:`\\dot\\delta = 0` (Coulomb
    friction), curvature growing with :math:`|\\delta|` (a hardening spring).
    The twists are the model's, so the view is only as good as the model.
    """
    ch = next(iter(comparison.measured)) if channel is None else channel
    names = list(comparison.twists) if connections is None else list(connections)
    ax = _pairs(ax, len(names), pair_height=210, side_by_side=True)
    e = comparison.residual[ch]
    unit = comparison.units.get(ch, "")
    for j, name in enumerate(names):
        d, dd = comparison.twists[name]
        for i, (x, what) in enumerate(((d, "twist"), (dd, "twist rate"))):
            a = ax[i, j]
            a.plot(x, e, ".", ms=1.5, alpha=0.4, color="C3", rasterized=True)
            a.axvline(0.0, color="k", lw=0.6)
            a.set_xlabel(f"{name} {what} [{_twist_unit(comparison, name, i)}]")
            a.set_ylabel(f"residual of {ch} [{unit}]" if j == 0 else "")
        ax[0, j].set_title(name, fontsize=9)
    return ax


def plot_ladder(ladder, ax=None):
    """Held-out error against ladder step ("watch the error fall").

    Parameters
    ----------
    ladder : nvhlib.identification.diagnosis.Ladder
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    from nvhlib.viz.plotting import new_axes

    ax = new_axes(aspect=0.5) if ax is None else ax
    steps = np.arange(len(ladder.errors))
    labels = ["starting model"] + [f"+ {e}\n({s})" for e, s in ladder.effects]
    ax.plot(steps, ladder.errors, "o-", color="C0")
    for x, y in zip(steps, ladder.errors, strict=True):
        ax.annotate(f"{y:.3f}", (x, y), xytext=(6, 4), textcoords="offset points", fontsize=8)
    ax.set_xticks(steps, labels, fontsize=8)
    ax.set_xlim(-0.3, max(len(steps) - 0.7, 0.7))
    ax.set_ylim(0, 1.15 * max(ladder.errors))
    ax.set_xlabel("ladder step")
    ax.set_ylabel("held-out NRMSE [1]")
    ax.set_title("watch the error fall", fontsize=9)
    return ax


def plot_candidates(diagnosis, ax=None):
    """Held-out error of every candidate (horizontal bars, best on top).

    Parameters
    ----------
    diagnosis : nvhlib.identification.diagnosis.Diagnosis
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    from nvhlib.viz.plotting import new_axes

    cands = diagnosis.candidates
    ax = new_axes(height=26 * len(cands) + 110) if ax is None else ax
    y = np.arange(len(cands))[::-1]
    colors = ["C2" if c.claimed else ("0.6" if c.effect != "none" else "C0") for c in cands]
    ax.barh(y, [c.heldout_error for c in cands], color=colors)
    ax.set_yticks(y, [f"{c.effect} @ {c.site}" for c in cands], fontsize=8)
    base = diagnosis.baseline.heldout_error
    ax.axvline(base, color="C0", lw=0.8, ls="--", label="starting model")
    ax.axvline(
        (1 - diagnosis.threshold) * base,
        color="k",
        lw=0.8,
        ls=":",
        label=f"claim threshold (-{100 * diagnosis.threshold:.0f} %)",
    )
    a = getattr(diagnosis, "assessment", None)
    if a is not None and a.noise_error > 0:
        ax.axvline(a.noise_error, color="C3", lw=0.8, ls="-.", label="estimated noise level")
    ax.set_xlabel("held-out NRMSE [1]")
    kind = a.kind if a is not None else ""
    named = ", ".join(diagnosis.verdict)
    ax.set_title(
        "candidates (green: claimed); verdict: " + (f"{kind} {named}".strip() or "-"),
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="best")
    return ax


def plot_signature(comparison, channel=None, connection=None, ax=None):
    """Residual of one channel in time, in the spectrum and against one connection.

    Parameters
    ----------
    comparison : nvhlib.identification.compare.Comparison
        Typically :func:`nvhlib.identification.diagnosis.signature`.
    channel : str, optional
        Output channel (default the first).
    connection : str, optional
        Connection of the restoring-force panels (default the first twist).
    ax : ndarray of matplotlib.axes.Axes, shape (2, 2), optional
        Time, PSD (top); residual against twist and twist rate (bottom).

    Returns
    -------
    ndarray of matplotlib.axes.Axes, shape (2, 2)
        The axes drawn into.

    Examples
    --------
    >>> from nvhlib.identification.diagnosis import signature
    >>> plot_signature(signature("coulomb_friction", "quarter_car", time=1.0)).shape
    (2, 2)
    """
    ch = next(iter(comparison.measured)) if channel is None else channel
    name = next(iter(comparison.twists)) if connection is None else connection
    if ax is None:
        from nvhlib.viz.figures import figure

        _fig, ax = figure(2, 2, aspect=0.72)
    ax = np.asarray(ax, dtype=object).reshape(2, 2)
    unit = comparison.units.get(ch, "")
    t = comparison.time
    ax[0, 0].plot(t, comparison.measured[ch], lw=0.8, color="0.35", label="with the effect")
    ax[0, 0].plot(t, comparison.simulated[ch], lw=0.8, color="C0", label="without")
    ax[0, 0].plot(t, comparison.residual[ch], lw=0.8, color="C3", label="residual")
    ax[0, 0].set_xlabel("time [s]")
    ax[0, 0].set_ylabel(f"{ch} [{unit}]")
    ax[0, 0].legend(fontsize=8)
    ax[0, 0].set_title(comparison.label, fontsize=9)
    plot_residual_psd(comparison, ch, ax=ax[0, 1])
    ax[0, 1].set_title("residual spectrum", fontsize=9)
    plot_restoring(comparison, ch, [name], ax=np.array([[ax[1, 0]], [ax[1, 1]]]))
    ax[1, 1].set_ylabel(ax[1, 0].get_ylabel())
    return ax


def plot_confusion(confusion, ax=None):
    """Confusion matrix: hidden effect (rows) against claimed effect (columns).

    Parameters
    ----------
    confusion : list of dict
        ``{"hidden": str, "claimed": str, "count": int}`` entries, as stored
        by ``benchmarks/diagnosis_robustness.py`` under ``"confusion"``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (new figure if ``None``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.

    Examples
    --------
    >>> ax = plot_confusion([{"hidden": "a:none", "claimed": "none", "count": 3}])
    >>> ax.get_xlabel()
    'claimed'
    """
    from nvhlib.viz.plotting import new_axes

    hidden = list(dict.fromkeys(c["hidden"] for c in confusion))
    claimed = sorted({c["claimed"] for c in confusion})
    matrix = np.zeros((len(hidden), len(claimed)), dtype=int)
    for c in confusion:
        matrix[hidden.index(c["hidden"]), claimed.index(c["claimed"])] += c["count"]
    ax = new_axes(height=max(300, 19 * len(hidden) + 200)) if ax is None else ax
    ax.imshow(matrix, cmap="Blues", vmin=0, aspect="auto")
    top = matrix.max() or 1
    for i, j in zip(*np.nonzero(matrix), strict=True):
        color = "white" if matrix[i, j] > 0.6 * top else "black"
        ax.text(j, i, str(matrix[i, j]), ha="center", va="center", fontsize=8, color=color)
    ax.set_xticks(range(len(claimed)), claimed, rotation=60, ha="right", fontsize=8)
    ax.set_yticks(range(len(hidden)), hidden, fontsize=8)
    ax.set_xlabel("claimed")
    ax.set_ylabel("hidden")
    ax.set_title("confusion matrix (counts of records)", fontsize=9)
    return ax


# -- private helpers ---------------------------------------------------------
def _pairs(ax, n, pair_height, ratios=(1, 1), side_by_side=False):
    """Axes of shape (2, n): a pair of panels per channel or connection.

    The pairs are stacked down the column (one pair per row, the two panels
    one above the other, or side by side), so that a figure with many
    channels stays as wide as the book's column and its text legible.
    """
    if ax is not None:
        return np.asarray(ax, dtype=object).reshape(2, n)
    from nvhlib.viz.figures import figure

    if side_by_side:  # the panels show one residual: one y-axis for all
        _fig, grid = figure(n, 2, height=pair_height * n, squeeze=False, sharey=True)
        return np.asarray(grid, dtype=object).T.reshape(2, n)
    _fig, grid = figure(
        2 * n,
        1,
        height=pair_height * n,
        squeeze=False,
        gridspec_kw={"height_ratios": list(ratios) * n},
    )
    grid = np.asarray(grid, dtype=object)[:, 0]
    for j in range(n):
        grid[2 * j + 1].sharex(grid[2 * j])
    return np.array([grid[0::2], grid[1::2]], dtype=object).reshape(2, n)


def _twist_unit(comparison, name, derivative):
    base = (getattr(comparison, "twist_units", None) or {}).get(name, "rad")
    return base + "/s" if derivative else base
