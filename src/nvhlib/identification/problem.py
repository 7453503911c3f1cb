"""An identification problem: a model, its parameters, and the record it is compared with.

:class:`Problem` binds a model (a scenario's, possibly with effects added),
a full parameter set, the free parameters and a measurement.  It
simulates the record's channels (:meth:`Problem.simulate`, through
:func:`nvhlib.identification.simulation.simulate_record`: the linear
response, or the one nonlinear simulator) and gives the normalised
residuals a calibration minimises (:meth:`Problem.residuals`): measured
minus simulated over a training window, each channel divided by the
standard deviation of its measured signal so that channels in different
units weigh alike.  :func:`build_problem` assembles one.
"""

from dataclasses import dataclass

import numpy as np

from nvhlib.core.timeresponse import TimeResponseData
from nvhlib.identification.effects import get_effect
from nvhlib.identification.operating_point import (
    initial_speeds,
    operating_velocity,
    record_start,
)
from nvhlib.identification.scenarios import GROUND
from nvhlib.identification.simulation import simulate_record

__all__ = ["Problem", "ProblemSimulation", "build_problem", "effect_parameters"]


@dataclass
class Problem:
    """A model, its parameters and a measurement to compare it with.

    Attributes
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
    model : nvhlib.core.model.Model
        The scenario's model with ``effects`` added.
    values : dict of str to float
        A value for every symbol [SI].
    free : list of FreeParameter
    effects : list of tuple of str
        ``(effect, site)`` pairs added to the scenario's model.
    measurement : nvhlib.identification.measurement.Measurement
    train : slice
        Samples used for fitting (after a declared settling window).
    start : str
        Where the simulation starts (:mod:`nvhlib.identification.simulation`):
        ``"steady"`` (absolute, at the steady state of the first samples),
        ``"rest"`` (absolute, zero deflections) or ``"first_sample"``
        (deviations about the first sample, elements relaxed).
    """

    scenario: object
    model: object
    values: dict
    free: list
    effects: list
    measurement: object
    train: slice
    start: str = "first_sample"

    def inputs(self):
        """Model input signals (deviations from the operating point), by model input name.

        Returns
        -------
        dict of str to ndarray, shape (N,)
            Each measured input channel under its model input name [SI]; with
            an operating speed and ``start="first_sample"``, model inputs are
            deviations from their first sample.
        """
        m = self.measurement
        out = {}
        model_inputs = self.model.inputs
        for channel, (name, _unit) in self.scenario.inputs.items():
            sig = np.asarray(m.inputs[channel], dtype=float)
            deviation = (
                self.start == "first_sample"
                and self.scenario.speed is not None
                and name in model_inputs
            )
            out[name] = sig - sig[0] if deviation else sig
        return out

    def offsets(self):
        """Value of each output channel at the operating point.

        With an operating speed (the scenario's ``speed``), velocity channels
        carry it; the records start there in steady state, so the mean of
        the first 0.1 s is their offset.  Other channels, and every channel
        of a scenario without an operating speed, have none.

        Returns
        -------
        dict of str to float
            Offset per output channel [SI unit of the channel].
        """
        off = {ch: 0.0 for ch in self.scenario.outputs}
        if self.scenario.speed is None or self.start != "first_sample":
            # absolute simulation: the model's velocities are the channels'
            return off
        n0 = max(1, min(len(self.measurement.time) // 10, int(0.1 * self.scenario.sample_rate)))
        for ch in self.scenario.outputs:
            if self.scenario.output_spec(ch, self.model).startswith("velocity:"):
                off[ch] = float(np.mean(self.measurement.outputs[ch][:n0]))
        return off

    def simulate(self, parameters=None, substeps=4, samples=None):
        """Simulate the outputs, as measured channels (operating point added back).

        Parameters
        ----------
        parameters : dict of str to float, optional
            Values of the model symbols [SI] (default :attr:`values`).
        substeps : int
            Grid steps per sample interval of the nonlinear simulator.
        samples : int, optional
            Simulate only the record's first ``samples`` samples (default all).
            The simulation is causal, so they are the same as those of the
            whole record's: a calibration scores its training window without
            simulating the held-out part.

        Returns
        -------
        ProblemSimulation
            The channels at the record's (first ``samples``) sample times, and
            the twist of every connection and element.
        """
        values = self.values if parameters is None else parameters
        sc = self.scenario
        specs = [sc.output_spec(ch, self.model) for ch in sc.outputs]
        n = len(self.measurement.time) if samples is None else max(2, int(samples))
        time = self.measurement.time[:n]
        relative = self.start == "first_sample"
        sim = simulate_record(
            self.model,
            values,
            time,
            {name: sig[:n] for name, sig in self.inputs().items()},
            [spec for spec in specs if spec != GROUND],
            reference_velocity=operating_velocity(self, values) if relative else None,
            substeps=substeps,
            start=self.start,
            speeds=None if relative else initial_speeds(self),
        )
        off = self.offsets()
        still = np.zeros(len(time))
        rows = [
            off[ch] + f * (still if spec == GROUND else sim.output(spec))
            for (ch, (_s, f, _u)), spec in zip(sc.outputs.items(), specs, strict=True)
        ]
        return ProblemSimulation(time, rows, list(sc.outputs), sim)

    def residual_size(self, window=None):
        """Number of residuals :meth:`residuals` returns.

        Parameters
        ----------
        window : slice, optional
            Samples scored (default the training window).

        Returns
        -------
        int
            Samples in the window times output channels.
        """
        window = self.train if window is None else window
        n = len(np.arange(len(self.measurement.time))[window])
        return n * len(self.scenario.outputs)

    def residuals(self, parameters=None, window=None):
        """Normalised residuals, channels stacked.

        Each channel's residual ``measured - simulated`` is divided by the
        standard deviation of the measured channel over the training window,
        or by the scenario's ``reference_level`` of the channel where that is
        larger.

        Parameters
        ----------
        parameters : dict of str to float, optional
            Values of the model symbols [SI] (default :attr:`values`).
        window : slice, optional
            Samples scored (default the training window).

        Returns
        -------
        ndarray
            The residuals of every channel, one after the other [1].
        """
        window = self.train if window is None else window
        # the simulation is causal: samples after the window are not needed
        stop = np.arange(len(self.measurement.time))[window].max(initial=0) + 1
        y = self.simulate(parameters, samples=stop)
        parts = []
        for ch in self.scenario.outputs:
            meas = self.measurement.outputs[ch]
            # a channel that hardly moves is not weighed as if it were all noise
            scale = max(np.std(meas[self.train]), self.scenario.reference_level.get(ch, 0.0))
            scale = scale or 1.0
            parts.append((meas[window] - y.output(ch)[window]) / scale)
        return np.concatenate(parts)


class ProblemSimulation(TimeResponseData):
    """A problem's simulated channels (operating point added back), with the model's twists.

    Parameters
    ----------
    time : ndarray, shape (N,)
        Sample times [s].
    outputs : sequence of ndarray, shape (N,)
        One simulated signal per output channel [SI unit of the channel].
    channels : sequence of str
        The output channels.
    simulation : nvhlib.identification.simulation.RecordSimulation
        The model's simulation (model outputs, inputs and twists).

    Attributes
    ----------
    twists : FrozenDict of str to tuple of ndarray
        ``(delta, delta_dot)`` of every connection and nonlinear element.
    simulation : nvhlib.identification.simulation.RecordSimulation
        The model's simulation.
    """

    def __init__(self, time, outputs, channels, simulation):
        super().__init__(time, np.array(outputs).reshape(len(channels), -1), channels)
        self._set("simulation", simulation)
        self._set("twists", simulation.twists)


def build_problem(
    scenario,
    measurement,
    effects=(),
    parameters=None,
    train_fraction=0.6,
    start=None,
    settling=None,
):
    """Assemble a :class:`Problem` from a scenario, added effects and a measurement.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
        Model, channels, free parameters and candidates.
    measurement : nvhlib.identification.measurement.Measurement
        Must hold every input and output channel of the scenario.
    effects : sequence of tuple of str
        ``(effect, site)`` pairs to add, in order.
    parameters : dict of str to float, optional
        Starting values overriding the nominal ones [SI].
    train_fraction : float
        Leading fraction of the record used for fitting (the rest is held out).
    start : {"steady", "rest", "first_sample"}, optional
        Where the simulation starts (see :class:`Problem`); default what the
        record declares, else ``"steady"`` if its first samples are steady
        (:func:`nvhlib.identification.operating_point.record_start`).
    settling : float, optional
        Settling window [s] left out of the fit (required with ``"rest"``).

    Returns
    -------
    Problem
        The scenario's model with the effects, every value, and the record.

    Raises
    ------
    ValueError
        For a missing channel, a train fraction outside (0.2, 1], or a
        record that does not start in steady state and declares nothing.

    Notes
    -----
    The effects' nominal values and bounds follow the record and the model
    (:mod:`nvhlib.identification.priors`, measured on the training window),
    with the scenario's ``effect_priors`` put in.

    Examples
    --------
    >>> from nvhlib.identification.synthetic import load_book_record
    >>> sc, rec = load_book_record("tipin_A")
    >>> p = build_problem(sc, rec, [("gear_lash", "driveshaft")])
    >>> [f.name for f in p.free], p.train
    (['k_c', 'k_d', 'c_d', 'c_v', 'b_driveshaft'], slice(0, 600, None))
    """
    for role, names in (("input", scenario.inputs), ("output", scenario.outputs)):
        have = measurement.inputs if role == "input" else measurement.outputs
        missing = [ch for ch in names if ch not in have]
        if missing:
            raise ValueError(
                f"measurement {measurement.source or measurement.scenario!r}: scenario "
                f"{scenario.name!r} needs {role} channels {missing} (have {list(have)})"
            )
    if not 0.2 < train_fraction <= 1.0:
        raise ValueError(f"train_fraction must be in (0.2, 1], got {train_fraction}")
    model = scenario.model()
    full = dict(scenario.values)
    free = list(scenario.free)
    n = len(measurement.time)
    if start is None:
        start, declared = record_start(scenario, measurement, model.inputs)
        settling = declared if settling is None else settling
    if start == "rest" and not (settling or 0) > 0:
        raise ValueError("build_problem: start='rest' needs a settling window (settling=<s>)")
    skip = int(np.ceil((settling or 0.0) * measurement.sample_rate))
    train = slice(skip, int(round(train_fraction * n)))
    for effect, site in effects:
        model, extra, fixed = effect_parameters(scenario, measurement, model, effect, site, train)
        full.update({p.name: p.nominal for p in extra})
        full.update(fixed)
        free += extra
    if parameters:
        full.update({k: v for k, v in parameters.items() if k in full})
    return Problem(scenario, model, full, free, list(effects), measurement, train, start)


def effect_parameters(scenario, measurement, model, effect, site, window=None):
    """Add one effect to a model with its priors scaled to the record.

    Parameters
    ----------
    scenario : nvhlib.identification.scenarios.Scenario
        Nominal values, input channels and ``effect_priors`` overrides.
    measurement : nvhlib.identification.measurement.Measurement
        The record (its inputs set the scales).
    model : nvhlib.core.model.Model
        The model to add the effect to (the scenario's, or with effects added).
    effect, site : str
        The effect and where.
    window : slice, optional
        Samples the scales are measured on (default the whole record).

    Returns
    -------
    model : nvhlib.core.model.Model
        The model with the effect (a copy).
    free : list of FreeParameter
        The effect's parameters, scaled, with the scenario's overrides.
    fixed : dict of str to float
        Values of new parameters that are not calibrated [SI].

    Examples
    --------
    >>> from nvhlib.identification.synthetic import load_book_record
    >>> sc, rec = load_book_record("tipin_A")
    >>> _m, free, _f = effect_parameters(sc, rec, sc.model(), "gear_lash", "driveshaft")
    >>> [p.name for p in free]
    ['b_driveshaft']
    """
    from nvhlib.identification.priors import effect_scale, override

    scale = effect_scale(scenario, measurement, site, window)
    model, extra, fixed = get_effect(effect).apply(model, site, scale)
    return model, override(extra, scenario.effect_priors), fixed
