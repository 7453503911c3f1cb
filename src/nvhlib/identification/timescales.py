"""Time and frequency scales of a record that follow from the model, not from a car.

How long the residual after an event is attributed to it, how long the windows
of "when is the model wrong?" are, and which frequency bands the spectral
error is split into: each follows from the model's damped natural
frequencies and the record's length and sample rate, so that a servo, a car
and a truck get their own scales (a mode slower than ``1 / duration`` does not
complete a period in the record and does not count).
"""

import math

import numpy as np

__all__ = ["ringing_period", "mode_bands"]


def ringing_period(natural_frequencies, duration):
    """Period of the lowest natural frequency that rings within a record.

    A mode slower than ``1 / duration`` does not complete a period in the
    record and does not count; without a mode that rings, a twentieth of the
    record.

    Parameters
    ----------
    natural_frequencies : array_like, shape (m,)
        Damped natural frequencies of the model [Hz] (zeros for rigid-body modes).
    duration : float
        Length of the record [s].

    Returns
    -------
    float
        The period [s].

    Examples
    --------
    >>> ringing_period([0.0, 4.0, 11.0], duration=5.0)
    0.25
    >>> ringing_period([0.0, 0.1], duration=5.0)  # no mode completes a period
    0.25
    """
    ringing = [float(f) for f in np.asarray(natural_frequencies, float) if f > 1.0 / duration]
    return 1.0 / min(ringing) if ringing else duration / 20


def mode_bands(natural_frequencies, duration, fs):
    """Frequency bands of the spectral error, one per mode that rings within the record.

    The edges lie at the geometric means of neighbouring natural frequencies,
    from ``1 / duration`` (a slower mode does not complete a period) to the
    Nyquist frequency: the bands follow the model, whatever the size of the
    machine.

    Parameters
    ----------
    natural_frequencies : array_like, shape (m,)
        Damped natural frequencies of the model [Hz].
    duration : float
        Length of the record [s].
    fs : float
        Sample rate [Hz].

    Returns
    -------
    list of tuple of float
        ``(low, high)`` of each band [Hz], increasing; one band from
        ``1 / duration`` to ``fs / 2`` when no mode lies between them.

    Examples
    --------
    >>> [(round(lo, 2), round(hi, 2)) for lo, hi in mode_bands([0.0, 1.0, 9.0], 10.0, 200.0)]
    [(0.1, 3.0), (3.0, 100.0)]
    """
    low, high = 1.0 / duration, fs / 2
    modes = sorted(float(f) for f in np.asarray(natural_frequencies, float) if low < f < high)
    edges = [low] + [math.sqrt(a * b) for a, b in zip(modes[:-1], modes[1:], strict=True)] + [high]
    return list(zip(edges[:-1], edges[1:], strict=True))
