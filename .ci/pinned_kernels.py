#!/usr/bin/env python3
"""Run a command with OpenBLAS's and numpy's AVX2 kernels, whatever the x86-64 CPU.

Usage: ``python .ci/pinned_kernels.py COMMAND [ARG ...]`` (every numerical recipe
of the Makefile runs through it).

Why: nbval compares the notebooks' committed outputs digit for digit, and
OpenBLAS and numpy choose their kernels by CPU at run time.  On a CPU with
AVX-512 the last bits of an eigenvalue or a sum differ from those of an AVX2
CPU, and a calibration can amplify them (a multistart that ends in another
minimum prints other fitted values).  Pinned to AVX2, every x86-64 CPU with
AVX2 and FMA (Intel since 2013, AMD since 2015) computes the same bits, so the
outputs recorded on one machine reproduce on the next.

How: ``OPENBLAS_CORETYPE=Haswell`` selects OpenBLAS's AVX2 kernels (numpy's and
scipy's copies both read it), and ``NPY_DISABLE_CPU_FEATURES`` lists numpy's
dispatch targets above AVX2 that this CPU has -- exactly those, since numpy
warns at import about a listed feature the CPU lacks.  A value the caller has
already set is kept.  A CPU that is not x86-64, or lacks AVX2 or FMA, runs
unpinned (a one-line note on stderr): its outputs may then differ in the last
digits from the committed ones.
"""

import os
import platform
import sys

#: numpy's names of the dispatch targets above AVX2 (numpy 2.4 groups them as
#: ``X86_V4``, ``AVX512_ICL``, ``AVX512_SPR``; older releases say ``AVX512F``, ...).
ABOVE_AVX2 = ("X86_V4", "AVX512")
X86_64 = ("x86_64", "AMD64")


def pinned_environment(environ, machine, features, dispatch):
    """The environment that pins the kernels, and a note when they cannot be pinned.

    Parameters
    ----------
    environ : mapping of str to str
        The caller's environment.
    machine : str
        ``platform.machine()``.
    features : mapping of str to bool
        numpy's ``__cpu_features__``: which features this CPU has.
    dispatch : sequence of str
        numpy's ``__cpu_dispatch__``: the targets its loops were built for.

    Returns
    -------
    env : dict of str to str
    note : str or None
    """
    env = dict(environ)
    if machine not in X86_64 or not (features.get("AVX2") and features.get("FMA3")):
        return env, f"kernels not pinned on this CPU ({machine}, no AVX2/FMA or not x86-64)"
    env.setdefault("OPENBLAS_CORETYPE", "Haswell")
    above = [f for f in dispatch if f.startswith(ABOVE_AVX2) and features.get(f)]
    if above:
        env.setdefault("NPY_DISABLE_CPU_FEATURES", " ".join(above))
    return env, None


def _numpy_cpu():
    try:
        from numpy._core import _multiarray_umath as umath
    except ImportError:  # numpy < 2
        from numpy.core import _multiarray_umath as umath
    return dict(umath.__cpu_features__), list(umath.__cpu_dispatch__)


def main(argv):
    if not argv:
        print("usage: pinned_kernels.py COMMAND [ARG ...]", file=sys.stderr)
        return 2
    features, dispatch = _numpy_cpu()
    env, note = pinned_environment(os.environ, platform.machine(), features, dispatch)
    if note:
        print(f"pinned_kernels: {note}", file=sys.stderr)
    try:
        os.execvpe(argv[0], argv, env)  # replaces this process
    except OSError as err:
        print(f"pinned_kernels: cannot run {argv[0]!r}: {err.strerror}", file=sys.stderr)
        return 127
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
