"""Fixed-grid exact integration: each mode solved in closed form between grid nodes.

Every mode of the simulator is affine in its inputs (see
:mod:`nvhlib.nonlinear.modes`),

.. math::

    \\dot x = A x + B w(t, x), \\qquad x = [q; \\dot q], \\quad w = [u; s; z; p; 1].

With the inputs varying linearly between the nodes of a grid of step
:math:`h` (first-order hold), one step is exact:

.. math::

    x_{k+1} = \\Phi x_k + \\Gamma_0 w_k + \\Gamma_1 w_{k+1}, \\qquad
    \\Phi = e^{Ah},

with :math:`\\Phi, \\Gamma_0, \\Gamma_1` from the exponential of an augmented
matrix (:func:`nvhlib.linear.response.discretise`; no diagonalisation, so the
defective state matrices of free rigid-body modes and locked clutches need
no special treatment).  A window of nodes is propagated at once by a
doubling scan (:math:`\\lceil\\log_2 N\\rceil` matrix products for
:math:`N` nodes).  Inputs that read the state (an engine torque map of the
engine speed) and the non-affine parts of element forces (a cubic spring
term, a Hooke joint's twist) are iterated to consistency on each window:
the fixed point is the implicit first-order-hold scheme, of second order in
:math:`h` for those terms (a window that does not converge is halved).

The grid is one uniform grid from the start time; a sampled input whose
samples lie on grid nodes (a measured record, with ``dt`` a fraction of
its sample interval) needs no stop at them, and only breakpoints off the
grid end a segment (with a partial step).

Every guard is affine in :math:`(x, w)`, so all guards are evaluated on the
window with one matrix product.  A sign change between two nodes, or a dip
below zero inside a step (seen from the guard's exact derivatives at both
ends), is located with a root finder on the quintic Hermite interpolant of
the guard (values, first and second derivatives at both ends are exact),
then checked on the exact solution :math:`x(t_k + \\tau)` and refined by
Newton steps until the guard residual over its rate is below ``event_tol``.
The simulation continues in the new mode from the event; after an event the
window starts short and doubles while no event comes, so that a record
with many events (dry friction on a rough road) does not propagate long
windows that are cut short.

The energy accumulators are integrated by Simpson's rule on each step with
the exact mid-step state, an error of order :math:`(h\\omega)^4/2880` for a
component at :math:`\\omega`; ``audit=False`` skips them (calibration).

This module is longer than 500 lines because the window propagation, the
crossing search and the event location on the quintic interpolant share
one discretisation and one set of node arrays; apart they would pass them
all around.
"""

import numpy as np
from scipy.optimize import brentq

from nvhlib.errors import SimulationError, TransitionError, UnsupportedElementError
from nvhlib.linear.response import discretise
from nvhlib.nonlinear.run import Run

__all__ = ["ExactRun", "exact_grid"]

#: Shortest window after an event [nodes]; it doubles up to ``window``.
FIRST_WINDOW = 256


def exact_grid(t0, tf, dt, time=None):
    """Step of the uniform grid of the exact integrator.

    Parameters
    ----------
    t0, tf : float
        Start and end [s].
    dt : float
        Largest step [s].
    time : ndarray, optional
        Requested sample times; if uniform, the step divides their interval.

    Returns
    -------
    float
        The step :math:`h \\le` ``dt`` [s].

    Examples
    --------
    >>> exact_grid(0.0, 1.0, 0.3)
    0.25
    >>> round(exact_grid(0.0, 1.0, 1e-3, np.linspace(0.0, 1.0, 201)), 9)
    0.001
    """
    if time is not None and time.size > 2:
        steps = np.diff(time)
        delta = float(steps.mean())
        if np.abs(steps - delta).max() <= 1e-9 * delta:
            return delta / max(1, int(np.ceil(delta / dt - 1e-9)))
    return (tf - t0) / max(1, int(np.ceil((tf - t0) / dt - 1e-9)))


class ExactRun(Run):
    """State of one fixed-grid run.

    Parameters
    ----------
    system : nvhlib.nonlinear.system.NonlinearSystem
        The system.
    bound : nvhlib.signals.inputs.BoundInputs
        The input signals.
    memory : ndarray
        Initial element memory.
    reference_velocity : ndarray or None
        See :func:`nvhlib.nonlinear.simulate`.
    options : dict
        As for :class:`~nvhlib.nonlinear.run.Run`, plus ``origin``, ``h`` and
        ``end`` (the grid), ``window`` (nodes propagated at once, at most) and
        ``audit`` (integrate the energy accumulators).
    """

    def __init__(self, system, bound, memory, reference_velocity, options):
        super().__init__(system, bound, memory, reference_velocity, options)
        self.origin, self.h = float(options["origin"]), float(options["h"])
        self.window_size = int(options["window"])
        self.n_windows = self.n_iterations = self.n_expm = 0
        self._blocks = []  # (times, states+acc, segment) arrays, in order
        # the time-only inputs on every grid node, evaluated once for the run
        n_nodes = int(np.floor((options["end"] - self.origin) / self.h + 1e-9)) + 1
        self.grid = self.origin + self.h * np.arange(n_nodes)
        self.W_grid = np.zeros((n_nodes, system.n_w))
        self.W_grid[:, -1] = 1.0
        if bound.time_only:
            self.W_grid[:, bound.time_only] = bound.evaluate(self.grid, which=bound.time_only)

    # -- bookkeeping -------------------------------------------------------
    def record(self, t, y):
        """Store one sample of the present segment.

        Parameters
        ----------
        t : float
            Time [s].
        y : ndarray
            State and accumulators.
        """
        self._blocks.append((np.array([t]), np.asarray(y, float)[None, :].copy(), self.segment))

    def samples(self, time, tf, event_samples=False):
        """Return the states at the requested times, or at the grid nodes.

        Parameters
        ----------
        time : ndarray or None
            Requested times [s].
        tf : float
            End time [s].
        event_samples : bool
            Also one sample at each event (after the switch).

        Returns
        -------
        tuple
            ``(t, x, segment)``.
        """
        self.t_steps = np.concatenate([b[0] for b in self._blocks])
        self.y_steps = np.vstack([b[1] for b in self._blocks])
        self.s_steps = np.concatenate([np.full(b[0].size, b[2]) for b in self._blocks])
        return super().samples(time, tf, event_samples)

    def stats(self):
        """Return the counters of the run, plus the grid's.

        Returns
        -------
        dict
            Also ``samples``, ``windows``, ``iterations``, ``expm``, ``dt``.
        """
        out = super().stats()
        out.update(
            {
                "rhs_calls": 0,
                "samples": int(sum(b[0].size for b in self._blocks)),
                "windows": self.n_windows,
                "iterations": self.n_iterations,
                "expm": self.n_expm,
                "dt": self.h,
            }
        )
        return out

    # -- discretisation ------------------------------------------------------
    def discretisation(self, cm, h):
        """Cached discretisation of a mode for the grid step ``h``.

        Parameters
        ----------
        cm : nvhlib.nonlinear.modes.CompiledMode
            The mode.
        h : float
            Step [s].

        Returns
        -------
        dict
            ``A, B`` (continuous), ``Phi, G0, G1`` (one step), ``powers``
            (``Phi^(2^p)``), ``half`` (half a step), ``series`` (power series
            of ``A`` for steps up to ``2h``, see :meth:`step`) and ``Gx``
            (the guard matrix of the states).
        """
        key = (round(h, 15), self.window_size)
        hit = cm.exact_cache.get(key)
        if hit is not None:
            return hit
        A, B = cm.state_matrices()
        self.n_expm += 1
        Phi, G0, G1 = discretise(A, B, h, "foh")
        powers = [Phi]
        while 2 ** len(powers) <= self.window_size + 1:
            powers.append(powers[-1] @ powers[-1])
        Gx, Gw = cm.guard_matrices()
        GA = Gx @ A
        hit = {
            "A": A,
            "B": B,
            "Phi": Phi,
            "G0": G0,
            "G1": G1,
            "powers": powers,
            "series": _power_series(A, B, 2 * h),
            "Gx": Gx,
            "Gw": Gw,
            "GA": GA,
            "GB": Gx @ B,
            "GAA": GA @ A,
            "GAB": GA @ B,
        }
        hit["half"] = self.step(hit, h / 2)
        cm.exact_cache[key] = hit
        return hit

    def step(self, disc, tau):
        """``(Phi, G0, G1)`` of a step ``tau`` (first-order hold), by the power series of ``A``.

        .. math::

            \\Phi = \\sum_k \\frac{(A\\tau)^k}{k!}, \\quad
            G_a = \\sum_k \\frac{\\tau^{k+1} A^k B}{(k+1)!}, \\quad
            G_1 = \\sum_k \\frac{\\tau^{k+1} A^k B}{(k+2)!}, \\quad G_0 = G_a - G_1,

        truncated where the terms fall below 1e-17 for ``tau <= 2h``; longer
        steps use the matrix exponential.

        Parameters
        ----------
        disc : dict
            From :meth:`discretisation`.
        tau : float
            Step [s].

        Returns
        -------
        tuple of ndarray
            ``(Phi, G0, G1)``.
        """
        series = disc["series"]
        if series is None or tau > series[2]:
            self.n_expm += 1
            return discretise(disc["A"], disc["B"], tau, "foh")
        Ak, AkB, _ = series
        K, s = Ak.shape[0], Ak.shape[1]
        powers = tau ** np.arange(K + 1)
        c_phi = powers[:K] / _FACT[:K]
        c_a = powers[1:] / _FACT[1 : K + 1]
        c_b = powers[1:] / _FACT[2 : K + 2]
        Phi = (c_phi @ Ak.reshape(K, -1)).reshape(s, s)
        G = (np.vstack([c_a, c_b]) @ AkB.reshape(K, -1)).reshape(2, s, -1)
        return Phi, G[0] - G[1], G[1]

    # -- integration ---------------------------------------------------------
    def integrate(self, t, y, key, stop):
        """Integrate in one mode from ``t`` until an event or ``stop``.

        Parameters
        ----------
        t : float
            Start [s].
        y : ndarray
            State and accumulators.
        key : tuple of str
            The modes.
        stop : float
            End of the segment [s] (an off-grid breakpoint or the end).

        Returns
        -------
        tuple
            ``(t, y, key)`` at ``stop`` or after the event.
        """
        sysm = self.sys
        n2 = 2 * sysm.n
        cm = sysm.mode(key)
        _check_mode(sysm, cm, key)
        disc = self.discretisation(cm, self.h)
        Gx, Gw = cm.guard_matrices()
        x, acc = y[:n2].copy(), y[n2:].copy()
        w_now = self.w(cm, t, x)
        armed = self._armed(Gx, Gw, x, w_now)
        length = FIRST_WINDOW
        while t < stop:
            ts, j0 = self._nodes(t, stop, length)
            X, W = self._window(cm, ts, j0, x, w_now, disc)
            ts = ts[: X.shape[0]]  # a window whose iteration did not converge was halved
            self.n_windows += 1
            self.n_steps += len(ts) - 1
            G = X @ Gx.T + W @ Gw.T
            hit = _first_crossing(armed, G, X, W, ts, disc, Gw)
            steps_acc = self._quadrature(cm, ts, X, W, disc) if self.audit else None
            if hit is not None:
                return self._event(cm, key, disc, ts, X, W, acc, steps_acc, hit)
            nodes_acc = acc + np.cumsum(steps_acc, axis=0) if self.audit else _zeros(ts, acc)
            self._store(ts, X, nodes_acc)
            self.dense.append((ts[0], ts[-1], _WindowDense(ts, X, W, disc), self.segment))
            armed = armed | np.any(G[1:] > 0, axis=0)
            t, x, w_now, acc = float(ts[-1]), X[-1].copy(), W[-1].copy(), nodes_acc[-1]
            length = min(2 * length, self.window_size)
        return t, np.concatenate([x, acc]), key

    def _armed(self, Gx, Gw, x, w):
        # armed: positive, or zero to round-off (a guard reaching zero at the very instant
        # of the previous event, e.g. lash grazing the band edge, fires at once)
        g = Gx @ x + Gw @ w
        roundoff = 1e-12 * (np.abs(Gx) @ np.abs(x) + np.abs(Gw) @ np.abs(w))
        armed = (g > 0) | (np.abs(g) <= roundoff)
        for j in self.disarm:  # a guard that just fired without a switch re-arms when > 0
            armed[j] = False
        self.disarm = set()
        return armed

    def _nodes(self, t, stop, length):
        """``t`` and the next grid nodes (at most ``length``), ending at ``stop`` if reached.

        Returns the node times and the grid index of the first grid node.
        """
        h, origin = self.h, self.origin
        j0 = int(np.floor((t - origin) / h + 1e-9)) + 1
        if origin + j0 * h - t < 1e-6 * h:  # a node closer than 1e-6 h is skipped
            j0 += 1
        nodes = self.grid[j0 : j0 + length]
        inside = nodes[nodes < stop - 1e-6 * h]
        if inside.size < length:
            return np.concatenate([[t], inside, [stop]]), j0
        return np.concatenate([[t], inside]), j0

    def _event(self, cm, key, disc, ts, X, W, acc, steps_acc, hit):
        k, j, u, _coeffs = hit  # guard j crosses zero in step k (ts[k] -> ts[k + 1]) at u
        t_e, x_e, w_e, err = self._locate(cm, j, ts, X, W, k, u, disc)
        self.n_steps -= len(ts) - 2 - k
        if self.audit:
            nodes_acc = acc + np.cumsum(steps_acc[:k], axis=0)
            acc_k = nodes_acc[-1] if k else acc
            acc_e = acc_k + self._partial_quadrature(cm, ts[k], X[k], W[k], t_e, x_e, w_e, disc)
        else:
            nodes_acc, acc_e = _zeros(ts[: k + 1], acc), acc
        self._store(ts[: k + 1], X[: k + 1], nodes_acc)
        ts_d = np.append(ts[: k + 1], t_e)
        X_d = np.vstack([X[: k + 1], x_e])
        W_d = np.vstack([W[: k + 1], w_e])
        self.dense.append((ts_d[0], t_e, _WindowDense(ts_d, X_d, W_d, disc), self.segment))
        y_e = np.concatenate([x_e, acc_e])
        self.record(t_e, y_e)
        return self.switch(cm, key, j, t_e, y_e, err)

    def _store(self, ts, X, nodes_acc):
        if len(ts) < 2:
            return
        self._blocks.append((ts[1:].copy(), np.hstack([X[1:], nodes_acc]), self.segment))

    def _window(self, cm, ts, j0, x0, w0, disc):
        """States and inputs on the nodes ``ts`` from ``x0``; state-dependent terms iterated."""
        sysm = self.sys
        bound = self.bound
        L = len(ts)
        W = np.empty((L, sysm.n_w))
        W[0] = w0
        on_grid = min(L - 1, self.grid.size - j0)
        if on_grid and abs(self.grid[j0 + on_grid - 1] - ts[on_grid]) > 1e-6 * self.h:
            on_grid -= 1  # the last node is a stop between grid nodes
        W[1 : 1 + on_grid] = self.W_grid[j0 : j0 + on_grid]
        if on_grid < L - 1:  # a stop off the grid
            W[1 + on_grid :] = 0.0
            W[1 + on_grid :, -1] = 1.0
            if bound.time_only:
                W[1 + on_grid :, bound.time_only] = bound.evaluate(
                    ts[1 + on_grid :], which=bound.time_only
                )
        W[1:, sysm.z_slice] = self.z
        steps = self._steps(ts, disc)
        iterated = bound.state_dependent + [col for _, col, _ in cm.nonaffine]
        if not iterated:
            return self._propagate(x0, W, steps, disc), W
        # predictor: quadratic Taylor expansion of the state from the window start
        A, B = disc["A"], disc["B"]
        xd = A @ x0 + B @ w0
        tau = (ts[1:] - ts[0])[:, None]
        X = np.vstack([x0, x0 + tau * xd + 0.5 * tau**2 * (A @ xd)])
        self._state_terms(cm, ts, X, W)
        scale = 1.0 + np.abs(W[:, iterated]).max()
        change = previous = np.inf
        for _ in range(40):
            self.n_iterations += 1
            X = self._propagate(x0, W, steps, disc)
            old = W[1:, iterated].copy()
            self._state_terms(cm, ts, X, W)
            change = np.abs(W[1:, iterated] - old).max()
            if change <= 1e-10 * scale:
                return X, W
            # the fixed point diverges on this window (a stiff polynomial spring over a long
            # window grows without bound, to overflow): give up at once and halve it
            if not change < 2.0 * previous:
                break
            previous = change
        if len(ts) > 2:
            half = len(ts) // 2 + 1
            return self._window(cm, ts[:half], j0, x0, w0, disc)
        names = [sysm.inputs[j] for j in bound.state_dependent]
        names += [sysm.element_names[i] for i, _, _ in cm.nonaffine]
        raise SimulationError(
            f"method='exact': the state-dependent terms of {names} did not converge at "
            f"t = {ts[0]:.9g} s (last change {change:.3g}); use a smaller dt, or method='DOP853'"
        )

    def _state_terms(self, cm, ts, X, W):
        """Fill the state-dependent signals and non-affine force columns of ``W[1:]``."""
        n = self.sys.n
        bound = self.bound
        if bound.state_dependent:
            Qt, Vt = X[1:, :n].T, X[1:, n:].T
            for j in bound.state_dependent:  # one column each, broadcast if constant
                W[1:, j] = bound.signals[j].evaluate(ts[1:], Qt, Vt)
        if cm.nonaffine:
            W[1:] = cm.complete_many(W[1:], ts[1:], X[1:], self.vref)

    def _steps(self, ts, disc):
        """``(Phi, G0, G1)`` of the first and last steps when they are not full steps."""
        h = self.h
        first = last = None
        h1 = ts[1] - ts[0]
        if abs(h1 - h) > 1e-9 * h:
            first = self.step(disc, h1)
        if len(ts) > 2:
            hl = ts[-1] - ts[-2]
            if abs(hl - h) > 1e-9 * h:
                last = self.step(disc, hl)
        return first, last

    def _propagate(self, x0, W, steps, disc):
        Phi, G0, G1, powers = disc["Phi"], disc["G0"], disc["G1"], disc["powers"]
        first, last = steps
        L = W.shape[0]
        X = np.empty((L, x0.size))
        X[0] = x0
        P1, F0, F1 = first if first is not None else (Phi, G0, G1)
        X[1] = P1 @ x0 + F0 @ W[0] + F1 @ W[1]
        end = L - 1 if last is None else L - 2  # last node reached by full steps
        if end >= 2:
            X[2 : end + 1] = W[1:end] @ G0.T + W[2 : end + 1] @ G1.T
            Z = X[1 : end + 1]
            d, p = 1, 0
            while d < Z.shape[0]:  # doubling scan: Z_k += Phi^d Z_{k-d}
                Z[d:] += Z[:-d] @ powers[p].T
                d, p = 2 * d, p + 1
        if last is not None:
            Pl, H0, H1 = last
            X[-1] = Pl @ X[-2] + H0 @ W[-2] + H1 @ W[-1]
        return X

    def _rates(self, cm, ts, X, W):
        """Energy-accumulator integrands (as ``CompiledMode.rhs``) at many samples."""
        sysm = self.sys
        n, m = sysm.n, sysm.m
        q, v = X[:, :n], X[:, n:]
        out = np.empty((X.shape[0], len(sysm.accumulator_names)))
        out[:, :m] = W[:, :m] * (v @ sysm.B0)
        out[:, m] = np.einsum("ij,ij->i", v @ sysm.C.T, v)
        out[:, m + 1] = -np.einsum("ij,ij->i", q @ sysm.K_skew.T, v)
        if sysm.elements:
            out[:, m + 2 :] = cm.dissipation_rates(ts, X, W, self.vref)
        return out

    def _quadrature(self, cm, ts, X, W, disc):
        """Simpson's rule per step with the exact mid-step states, shape (steps, n_acc)."""
        Wm = 0.5 * (W[:-1] + W[1:])
        Ph, H0, H1 = disc["half"]
        Xm = X[:-1] @ Ph.T + W[:-1] @ H0.T + Wm @ H1.T
        hk = np.diff(ts)
        for k in {0, len(hk) - 1}:
            if abs(hk[k] - self.h) > 1e-9 * self.h:
                P, F0, F1 = self.step(disc, hk[k] / 2)
                Xm[k] = P @ X[k] + F0 @ W[k] + F1 @ Wm[k]
        tm = 0.5 * (ts[:-1] + ts[1:])
        if cm.nonaffine:  # mid-step non-affine forces from the mid-step states
            cm.complete_many(Wm, tm, Xm, self.vref)
        f = self._rates(cm, ts, X, W)
        fm = self._rates(cm, tm, Xm, Wm)
        return hk[:, None] / 6 * (f[:-1] + 4 * fm + f[1:])

    def _partial_quadrature(self, cm, t_k, x_k, w_k, t_e, x_e, w_e, disc):
        tau = t_e - t_k
        if tau <= 0:
            return 0.0
        wm = 0.5 * (w_k + w_e)
        Ph, H0, H1 = self.step(disc, tau / 2)
        xm = Ph @ x_k + H0 @ w_k + H1 @ wm
        if cm.nonaffine:
            cm.complete(wm, t_k + tau / 2, xm, self.vref)
        ts = np.array([t_k, t_k + tau / 2, t_e])
        f = self._rates(cm, ts, np.vstack([x_k, xm, x_e]), np.vstack([w_k, wm, w_e]))
        return tau / 6 * (f[0] + 4 * f[1] + f[2])

    def _locate(self, cm, j, ts, X, W, k, u, disc):
        """Guard j's root in step k (at ``u`` on its quintic), checked on the exact solution."""
        Gx, Gw = cm.guard_matrices()
        A, B = disc["A"], disc["B"]
        hk = ts[k + 1] - ts[k]
        tau = u * hk
        slope = (W[k + 1] - W[k]) / hk
        err, x_t, w_t = np.inf, X[k], W[k]
        for _ in range(8):
            w_t = W[k] + slope * tau
            P, F0, F1 = self.step(disc, tau)
            x_t = P @ X[k] + F0 @ W[k] + F1 @ w_t
            g = Gx[j] @ x_t + Gw[j] @ w_t
            rate = Gx[j] @ (A @ x_t + B @ w_t) + Gw[j] @ slope
            err = abs(g / rate) if rate != 0 else (0.0 if g == 0 else np.inf)
            if err <= self.event_tol:
                break
            tau = float(np.clip(tau - g / rate, 0.0, hk)) if rate != 0 else tau
        if err > max(self.event_tol, 1e-6):
            label = cm.guard_labels[j]
            raise TransitionError(
                f"event of {label[0]!r} (guard {label[1]!r}) near t = {ts[k] + tau:.9g} s "
                f"could not be located to {self.event_tol:g} s (estimate {err:.3g} s)"
            )
        return float(ts[k] + tau), x_t, w_t, float(err)


class _WindowDense:
    """States at any time of a window: quintic Hermite between the exact nodes."""

    def __init__(self, ts, X, W, disc):
        self.ts, self.X, self.W, self.A, self.B = ts, X, W, disc["A"], disc["B"]

    def __call__(self, t):
        t = np.atleast_1d(np.asarray(t, float))
        ts, X, W, A, B = self.ts, self.X, self.W, self.A, self.B
        k = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(ts) - 2)
        hk = ts[k + 1] - ts[k]
        u = ((t - ts[k]) / hk)[:, None]
        slope = (W[k + 1] - W[k]) / hk[:, None]
        x0, x1 = X[k], X[k + 1]
        d0 = x0 @ A.T + W[k] @ B.T
        d1 = x1 @ A.T + W[k + 1] @ B.T
        s0 = d0 @ A.T + slope @ B.T
        s1 = d1 @ A.T + slope @ B.T
        c = _quintic(x0, d0, s0, x1, d1, s1, hk[:, None])
        return _poly5(c, u).T


def _zeros(ts, acc):
    return np.broadcast_to(acc, (max(len(ts) - 1, 0), acc.size))


def _check_mode(sysm, cm, key):
    if cm.guard_labels and cm.guard_matrices() is None:
        bad = cm.nonaffine_guards()
        raise UnsupportedElementError(
            f"method='exact' cannot run elements {bad} in mode "
            f"{dict(zip(sysm.element_names, key, strict=True))}: their guards are not affine "
            "in (delta, delta_dot, lambda, signals, memory); use method='DOP853'"
        )


def _quintic(p0, d0, s0, p1, d1, s1, h):
    """Quintic in u = tau/h with given value, slope and curvature at both ends."""
    dp = p1 - p0
    a, b = h * d0, h * d1
    e, f = h * h * s0, h * h * s1
    return (
        p0,
        a,
        0.5 * e,
        10 * dp - 6 * a - 4 * b - 1.5 * e + 0.5 * f,
        -15 * dp + 8 * a + 7 * b + 1.5 * e - f,
        6 * dp - 3 * a - 3 * b - 0.5 * e + 0.5 * f,
    )


_U = np.linspace(0.0, 1.0, 33)[1:-1]
_FACT = np.cumprod(np.concatenate([[1.0], np.arange(1.0, 80.0)]))


def _power_series(A, B, tau_max, tol=1e-17, k_max=60):
    """Powers ``A^k`` and ``A^k B`` while ``||A^k|| tau_max^k / k!`` exceeds ``tol`` (or None)."""
    Ak, AkB = [np.eye(A.shape[0])], [B.copy()]
    for k in range(1, k_max + 1):
        Ak.append(Ak[-1] @ A)
        AkB.append(A @ AkB[-1])
        term = max(np.abs(Ak[-1]).sum(axis=1).max(), np.abs(AkB[-1]).max()) * tau_max**k / _FACT[k]
        if term < tol and k >= 4:
            return np.array(Ak), np.array(AkB), tau_max
    return None


def _first_crossing(armed, G, X, W, ts, disc, Gw):
    """Earliest crossing ``(step, guard, u, quintic)`` of an armed guard, or None.

    ``u`` is the root of the guard's quintic in the step, as a fraction of it.

    A guard arms when it is positive; it crosses at the first sample where it
    is negative after that, or inside a step whose ends are both positive if
    its quintic interpolant dips below zero there (its exact rate is falling
    at the start of the step and rising at the end).
    """
    if G.shape[1] == 0:
        return None
    L, ng = G.shape
    pos = G > 0
    # index at which each guard is armed: 0 if armed at the start, else its first positive
    # sample after the start (a guard at zero to round-off at the start does not re-arm)
    later = pos[1:]
    arm_at = np.where(armed, 0, np.where(later.any(axis=0), later.argmax(axis=0) + 1, L))
    nodes = np.arange(L)[:, None]
    neg = ~pos & (G < 0) & (nodes > arm_at[None, :])
    k_neg = np.where(neg.any(axis=0), neg.argmax(axis=0) - 1, L)  # crossing in step k -> k + 1
    hk = np.diff(ts)[:, None]
    slope = (W[1:] - W[:-1]) / hk
    rate = X @ disc["GA"].T + W @ disc["GB"].T  # Gx (A x + B w) at the nodes
    sg = slope @ Gw.T
    r0, r1 = rate[:-1] + sg, rate[1:] + sg
    steps = nodes[:-1]
    dips = pos[:-1] & pos[1:] & (r0 < 0) & (r1 > 0) & (steps >= arm_at) & (steps < k_neg)
    k_dip, u_lo, u_hi = np.full(ng, L), np.zeros(ng), np.ones(ng)
    if dips.any():
        ks, js = np.nonzero(dips)
        c = _step_quintics(ks, js, G, X, W, hk, slope, r0, r1, disc)
        vals = _poly5(c[:, :, None], _U[None, :])
        hit = (vals < 0).any(axis=1)
        for k, j, row in zip(ks[hit], js[hit], vals[hit], strict=True):
            if k < k_dip[j]:  # earliest dip of guard j
                i = int(np.argmax(row < 0))
                k_dip[j], u_lo[j], u_hi[j] = k, (_U[i - 1] if i else 0.0), _U[i]
    # a guard armed at zero to round-off that is rising (an event just left its surface,
    # e.g. a knee crossed inwards) crosses, if at all, only after it has been positive
    rising = armed & ~pos[0] & (r0[0] > 0) & (k_neg == 0)
    for j in np.nonzero(rising)[0]:
        c0 = _step_quintics(np.zeros(1, int), np.array([j]), G, X, W, hk, slope, r0, r1, disc)
        vals = _poly5(c0[:, 0, None], _U)
        up = np.nonzero(vals > 0)[0]
        down = np.nonzero((vals < 0) & (np.arange(_U.size) > (up[0] if up.size else -1)))[0]
        if up.size and down.size:
            i = down[0]
            k_dip[j], u_lo[j], u_hi[j] = 0, _U[i - 1], _U[i]
        elif up.size:  # positive to the last interior point: the crossing is before node 1
            k_dip[j], u_lo[j], u_hi[j] = 0, _U[-1], 1.0
    use_dip = k_dip < k_neg
    use_dip |= rising & (k_dip == 0)
    k_cand = np.where(use_dip, k_dip, k_neg)
    first = int(k_cand.min())
    if first >= L:
        return None
    js = np.nonzero(k_cand == first)[0]
    c = _step_quintics(np.full(js.size, first), js, G, X, W, hk, slope, r0, r1, disc)
    best = None
    for col, j in enumerate(js):
        ua, ub = (u_lo[j], u_hi[j]) if use_dip[j] else (0.0, 1.0)
        root = _quintic_root(c[:, col], ua, ub)
        if best is None or root < best[0]:
            best = (root, (first, int(j), root, c[:, col]))
    return best[1]


def _step_quintics(ks, js, G, X, W, hk, slope, r0, r1, disc):
    """Quintic coefficients (6, pairs) of guard ``js[i]`` on step ``ks[i]``."""
    rows = np.arange(ks.size)
    sB = slope[ks] @ disc["GB"].T  # Gx B w', the input-rate part of the guard's curvature
    acc0 = (X[ks] @ disc["GAA"].T + W[ks] @ disc["GAB"].T + sB)[rows, js]
    acc1 = (X[ks + 1] @ disc["GAA"].T + W[ks + 1] @ disc["GAB"].T + sB)[rows, js]
    return np.array(
        _quintic(G[ks, js], r0[ks, js], acc0, G[ks + 1, js], r1[ks, js], acc1, hk[ks, 0])
    )


def _poly5(c, u):
    return ((((c[5] * u + c[4]) * u + c[3]) * u + c[2]) * u + c[1]) * u + c[0]


def _quintic_root(c, u_a, u_b):
    """Root in [u_a, u_b] of the quintic with coefficients c (value >= 0 at u_a, < 0 at u_b)."""
    pa, pb = _poly5(c, u_a), _poly5(c, u_b)
    if pa <= 0:
        return u_a
    if pb >= 0:
        return u_b
    return brentq(lambda u: _poly5(c, u), u_a, u_b, xtol=1e-14, rtol=4 * np.finfo(float).eps)
