"""Model versus measurement: residuals, metrics, and where the error lives.

:class:`Comparison` holds the measured and simulated channels of a
:class:`nvhlib.identification.problem.Problem` and answers the engineer's questions:

* how large is the error per channel (:meth:`Comparison.metrics`: NRMSE,
  fit index, spectral error per band, shuffle features);
* *when* is it large (:meth:`Comparison.windows`: share of residual energy
  per time window);
* *at which frequencies* (:meth:`Comparison.residual_psd`, next to the
  model's natural frequencies);
* *where in state space* (:meth:`Comparison.restoring`: residual against the
  relative twist and relative speed of every compliant or frictional
  connection -- a restoring-force view);
* is it noise (:meth:`Comparison.residual_tests`: whiteness and
  residual-input cross-correlation).

Definitions, per channel with measured :math:`y`, simulated :math:`\\hat y`,
residual :math:`e = y - \\hat y` over the scored samples:

.. math::

    \\mathrm{NRMSE} = \\frac{\\lVert e\\rVert_2}{\\lVert y - \\bar y\\rVert_2},\\qquad
    \\mathrm{fit} = 100\\,(1 - \\mathrm{NRMSE})\\ \\%,\\qquad
    E_{band} = 10\\log_{10}\\frac{\\int_{band} S_{ee}}{\\int_{band} S_{yy}}\\ \\mathrm{dB}.

Plots are in :mod:`nvhlib.viz.diagnosis_plots`.
"""

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import welch

from nvhlib.identification.residuals import noise_sigma, whiteness  # noqa: F401 (re-exported)
from nvhlib.identification.timescales import mode_bands, ringing_period

__all__ = ["Comparison", "compare", "nrmse"]


def nrmse(measured, simulated, reference=0.0):
    """Normalised root-mean-square error ``||y - y_hat|| / ||y - mean(y)||`` [1].

    Parameters
    ----------
    measured, simulated : ndarray, shape (N,)
    reference : float
        Smallest standard deviation to normalise by [unit of ``y``]: where the
        channel moves less than this (a sensor that reads little more than
        its own noise), the error is divided by ``sqrt(N) * reference``
        instead.

    Returns
    -------
    float

    Examples
    --------
    >>> y = np.sin(np.linspace(0, 2 * np.pi, 1000, endpoint=False))  # zero mean
    >>> round(nrmse(y, 0.9 * y), 3)
    0.1
    """
    y = np.asarray(measured, float)
    e = y - np.asarray(simulated, float)
    den = max(float(np.linalg.norm(y - y.mean())), math.sqrt(y.size) * reference)
    return float(np.linalg.norm(e) / den) if den > 0 else float(np.linalg.norm(e))


@dataclass
class Comparison:
    """Measured and simulated channels of one problem.

    Attributes
    ----------
    time : ndarray, shape (N,)
    measured, simulated : dict of str to ndarray, shape (N,)
        Output channels [SI].
    inputs : dict of str to ndarray, shape (N,)
        Measured inputs [SI].
    twists : dict of str to tuple of ndarray
        ``(delta, delta_dot)`` of every connection in the model.
    natural_frequencies : ndarray
        Damped natural frequencies of the (linear part of the) model [Hz].
    window : slice
        Samples scored (the held-out part, or everything).
    units : dict of str to str
    label : str
        Model description (effects added).
    features : dict or None
        Shuffle-feature channels and tip-in event times, where the scenario has them.
    twist_units : dict of str to tuple of str
        Units of each connection's twist and twist rate.
    reference : dict of str to float
        Smallest normalising standard deviation of a channel (see :func:`nrmse`) [SI].
    """

    time: np.ndarray
    measured: dict
    simulated: dict
    inputs: dict
    twists: dict
    natural_frequencies: np.ndarray
    window: slice
    units: dict
    label: str = ""
    features: object = None
    twist_units: dict = None
    reference: dict = field(default_factory=dict)

    def plot(self, kind="overlay", ax=None, **kwargs):
        """Plot the comparison (see :mod:`nvhlib.viz.diagnosis_plots`).

        Parameters
        ----------
        kind : {"overlay", "psd", "windows", "restoring"}
            Overlay with residual panel, residual PSD with the natural
            frequencies, residual energy per window, restoring-force view.
        ax : matplotlib.axes.Axes or ndarray of them, optional
        **kwargs
            Passed to the plot function (``channel``, ``channels``,
            ``connections``, ``length``).

        Returns
        -------
        matplotlib.axes.Axes or ndarray of them
        """
        from nvhlib.viz import diagnosis_plots as dp

        funcs = {
            "overlay": dp.plot_overlay,
            "psd": dp.plot_residual_psd,
            "windows": dp.plot_residual_windows,
            "restoring": dp.plot_restoring,
        }
        if kind not in funcs:
            raise ValueError(f"Comparison.plot: unknown kind {kind!r} (known: {', '.join(funcs)})")
        return funcs[kind](self, ax=ax, **kwargs)

    @property
    def residual(self):
        """dict of str to ndarray : measured minus simulated, per channel."""
        return {ch: self.measured[ch] - self.simulated[ch] for ch in self.measured}

    @property
    def fs(self):
        """float : sample rate [Hz]."""
        return 1.0 / (self.time[1] - self.time[0])

    def channel_errors(self):
        """NRMSE of each channel in the scored window.

        Returns
        -------
        dict of str to float
            :func:`nrmse` of each output channel [1].
        """
        w = self.window
        ref = self.reference
        return {
            c: nrmse(self.measured[c][w], self.simulated[c][w], ref.get(c, 0.0))
            for c in self.measured
        }

    def noise_errors(self):
        """NRMSE a perfect model would leave: the measurement noise of each channel [1].

        The noise of each channel is estimated from the second differences
        of its residual :math:`e = y - \\hat y` over the scored window: the
        model has taken out most of the signal, and what it missed is
        mostly smooth on the scale of a few samples, which differencing
        removes, while it multiplies white noise's variance by 6.  The
        median absolute deviation makes the estimate robust to the few
        samples where the residual jumps (a lash impact):

        .. math::

            \\hat\\sigma = \\frac{1.4826\\,\\mathrm{median}|\\Delta^2 e -
            \\mathrm{median}\\,\\Delta^2 e|}{\\sqrt 6}.

        Residual content near the Nyquist frequency inflates it: the
        estimate is an upper bound of the noise, tightest for the model
        that fits best.

        Returns
        -------
        dict of str to float
            :math:`\\hat\\sigma` divided by the channel's normalising
            standard deviation (as :func:`nrmse` divides) [1].
        """
        w = self.window
        out = {}
        for c, y in self.measured.items():
            y = np.asarray(y[w], float)
            sigma = noise_sigma(y - np.asarray(self.simulated[c][w], float))
            den = max(float(np.std(y)), self.reference.get(c, 0.0))
            out[c] = float(sigma / den) if den > 0 else 0.0
        return out

    def error(self):
        """Mean NRMSE over the channels in the scored window [1]."""
        return float(np.mean(list(self.channel_errors().values())))

    def metrics(self):
        """Per-channel metrics over the scored window.

        Returns
        -------
        dict of str to dict
            ``{"nrmse", "fit_percent", "band_error_db": {band: dB}}`` per channel
            (residual against signal power in each band of
            :func:`~nvhlib.identification.timescales.mode_bands`, keyed
            ``"<low>-<high> Hz"``), plus shuffle features for an acceleration
            channel when the scenario has them.
        """
        w = self.window
        n = self.time[w].size
        out = {}
        for ch in self.measured:
            y, yh = self.measured[ch][w], self.simulated[ch][w]
            e = nrmse(y, yh, self.reference.get(ch, 0.0))
            f, Syy = welch(y - y.mean(), fs=self.fs, nperseg=min(256, y.size))
            _, See = welch(y - yh, fs=self.fs, nperseg=min(256, y.size))
            bands = {}
            for lo, hi in mode_bands(self.natural_frequencies, n / self.fs, self.fs):
                sel = (f >= lo) & (f < hi)
                if sel.any() and Syy[sel].sum() > 0:
                    with np.errstate(divide="ignore"):  # an exact model gives -inf dB
                        ratio = 10 * np.log10(See[sel].sum() / Syy[sel].sum())
                    bands[f"{lo:.3g}-{hi:.3g} Hz"] = float(ratio)
            out[ch] = {"nrmse": e, "fit_percent": 100 * (1 - e), "band_error_db": bands}
            if self.features is not None and ch in self.features.get("channels", ()):
                out[ch]["shuffle"] = {
                    "measured": shuffle_features(
                        self.time, self.measured[ch], self.features["events"]
                    ),
                    "model": shuffle_features(
                        self.time, self.simulated[ch], self.features["events"]
                    ),
                }
        return out

    def scale(self, channel):
        """Normalising scale of a channel: its standard deviation, or its reference level.

        Parameters
        ----------
        channel : str
            An output channel.

        Returns
        -------
        float
            ``max(std(measured), reference level)`` [SI unit of the channel];
            1 for a channel that is constant and has no reference level.
        """
        return max(float(np.std(self.measured[channel])), self.reference.get(channel, 0.0)) or 1.0

    def residual_energy(self):
        """Residual energy per sample, all channels normalised by :meth:`scale`.

        Returns
        -------
        ndarray, shape (N,)
            :math:`\\sum_c (e_c / s_c)^2` [1].
        """
        energy = np.zeros(self.time.size)
        for ch, e in self.residual.items():
            energy += (e / self.scale(ch)) ** 2
        return energy

    def windows(self, length=None):
        """Share of the residual energy in consecutive windows.

        Parameters
        ----------
        length : float, optional
            Window length [s]; default :meth:`ringing_period` (a window per
            period of the model's lowest mode, whatever the size of the machine).

        Returns
        -------
        starts : ndarray
            Window start times [s].
        share : ndarray
            Fraction of the total residual energy (:meth:`residual_energy`)
            in each window [1].
        """
        length = self.ringing_period() if length is None else length
        n = max(1, int(round(length * self.fs)))
        energy = self.residual_energy()
        k = energy.size // n
        per = energy[: k * n].reshape(k, n).sum(axis=1)
        return self.time[: k * n : n], per / per.sum()

    def ringing_period(self):
        """Period of the lowest natural frequency that rings within the record.

        Returns
        -------
        float
            :func:`~nvhlib.identification.timescales.ringing_period` of
            :attr:`natural_frequencies` over the record's length [s].
        """
        return ringing_period(self.natural_frequencies, self.time.size / self.fs)

    def residual_psd(self, channel, nperseg=256):
        """Welch PSD of the residual of one channel (one-sided, [unit^2/Hz]).

        Returns
        -------
        f : ndarray [Hz]
        psd : ndarray
        """
        e = self.residual[channel][self.window]
        return welch(e - e.mean(), fs=self.fs, nperseg=min(nperseg, e.size))

    def restoring(self, channel):
        """Residual of a channel against each connection's twist and twist rate.

        Returns
        -------
        dict of str to tuple of ndarray
            ``(delta, delta_dot, residual)`` per connection.
        """
        e = self.residual[channel]
        return {name: (d, dd, e) for name, (d, dd) in self.twists.items()}

    def residual_tests(self, max_lag=20):
        """Whiteness and input cross-correlation of the residuals (scored window).

        For a residual that is white and independent of the input, 95 % of the
        normalised auto- and cross-correlation coefficients at lags 1..max_lag
        lie within :math:`\\pm 1.96/\\sqrt N`.

        Returns
        -------
        dict
            Per channel: ``whiteness`` (fraction of autocorrelation lags
            inside the band, 0.95 expected for white noise), ``max_xcorr``
            (largest absolute cross-correlation with any input over lags -max_lag..max_lag,
            in units of the 95 % band).  A residual that is exactly zero
            counts as white (1.0, 0.0).
        """
        out = {}
        w = self.window
        for ch, e in self.residual.items():
            e = e[w] - e[w].mean()
            N = e.size
            band = 1.96 / np.sqrt(N)
            if not e @ e > 0:
                # an exact fit (a sensor that reads zero, modelled as zero): nothing to test
                out[ch] = {"whiteness": 1.0, "max_xcorr": 0.0}
                continue
            ac = np.array([e[:-k] @ e[k:] for k in range(1, max_lag + 1)]) / (e @ e)
            xc = 0.0
            for u in self.inputs.values():
                u = u[w] - u[w].mean()
                den = np.sqrt((u @ u) * (e @ e)) or 1.0
                for k in range(-max_lag, max_lag + 1):
                    a, b = (e[k:], u[: N - k]) if k >= 0 else (e[: N + k], u[-k:])
                    xc = max(xc, abs(a @ b) / den)
            out[ch] = {
                "whiteness": float(np.mean(np.abs(ac) < band)),
                "max_xcorr": float(xc / band),
            }
        return out


def compare(problem, parameters=None, window=None):
    """Simulate a problem and compare it with its measurement.

    Parameters
    ----------
    problem : nvhlib.identification.problem.Problem
    parameters : dict of str to float, optional
        Parameter values by symbol name [SI] (default the problem's).
    window : slice, optional
        Samples to score (default: the held-out part after the training
        window, or everything if there is none).

    Returns
    -------
    Comparison
    """
    from nvhlib.linear.system import LinearSystem

    values = problem.values if parameters is None else parameters
    sim = problem.simulate(values)
    y = {ch: np.array(sim.output(ch)) for ch in problem.scenario.outputs}
    m = problem.measurement
    n = len(m.time)
    if window is None:
        stop = problem.train.stop or n
        window = slice(stop, n) if stop < n - 10 else slice(0, n)
    lin = LinearSystem(problem.model, values)
    lam = np.linalg.eigvals(lin.state_space().A)
    wn = np.abs(lam[lam.imag > 1e-6])
    fn = np.sort(np.abs(lam[lam.imag > 1e-6].imag)) / (2 * np.pi) if wn.size else np.array([])
    label = " + ".join(e for e, _s in problem.effects) or "starting model"
    features = None
    sc = problem.scenario
    acc = [ch for ch in sc.outputs if sc.output_spec(ch, problem.model).startswith("acceleration:")]
    if problem.scenario.speed is not None and acc:
        T = next(iter(m.inputs.values()))
        rises = np.nonzero((np.diff(T) > 0) & (np.abs(np.diff(T)) > 0.02 * np.ptp(T)))[0]
        events = (
            []
            if rises.size == 0
            else [float(m.time[rises[0]])]
            + [
                float(m.time[b])
                for a, b in zip(rises[:-1], rises[1:], strict=True)
                if m.time[b] - m.time[a] > 0.3
            ]
        )
        features = {"channels": acc, "events": events}
    return Comparison(
        np.asarray(m.time),
        {ch: m.outputs[ch] for ch in problem.scenario.outputs},
        y,
        dict(m.inputs),
        dict(sim.twists),
        fn,
        window,
        dict(m.units),
        label,
        features,
        _twist_units(problem.model, sim.twists),
        dict(problem.scenario.reference_level),
    )


def shuffle_features(time, accel, events, length=1.0):
    """Shuffle peak-to-peak amplitude and frequency after each tip-in.

    Parameters
    ----------
    time : ndarray, shape (N,) [s]
    accel : ndarray, shape (N,)
        Vehicle acceleration [m/s^2].
    events : list of float
        Tip-in start times [s].
    length : float
        Window after each event [s].

    Returns
    -------
    list of dict
        ``{"t": start, "peak_to_peak": [m/s^2], "frequency": [Hz]}``; the
        frequency from the mean interval between successive maxima.
    """
    out = []
    for t0 in events:
        sel = (time >= t0) & (time < t0 + length)
        a = accel[sel]
        if a.size < 10:
            continue
        d = a - np.convolve(a, np.ones(5) / 5, mode="same")
        peaks = np.nonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]) & (d[1:-1] > 0))[0]
        freq = float(1.0 / np.mean(np.diff(time[sel][peaks + 1]))) if peaks.size > 1 else 0.0
        out.append({"t": t0, "peak_to_peak": float(np.ptp(a)), "frequency": freq})
    return out


# -- private helpers ---------------------------------------------------------


def _twist_units(model, twists):
    units = {}
    for name in twists:
        e = model.elements.get(name)
        port = getattr(e, "a", None)
        units[name] = "m" if isinstance(port, str) and model.is_translational(port) else "rad"
    return units
