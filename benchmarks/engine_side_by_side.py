"""Benchmark: the one nonlinear engine against the code before it, side by side in one run.

Issue 12 replaced the two nonlinear simulators (``nonlinear/hybrid.py`` and
``nonlinear/piecewise.py``) by one engine (``nonlinear/simulate.py``, its
Runge-Kutta and fixed-grid exact integrators) and asked that the benchmarks
be no slower than before.  This script runs the same workloads with the
code of this checkout ("current") and with the code before the engine
(nvhlib at commit ``BASE_COMMIT``, extracted with ``git archive`` into a
temporary folder), each in a fresh Python process, alternating the two
versions, and prints one JSON line per run and a summary with the ratio
``base time / current time`` of each workload (above 1: the engine is
faster).  Workloads (the same calls in both versions, the API differences
bridged in :func:`workload`):

``forced_response``
    Nickmehr's 14-DOF driveline, four cylinder torques, 10 s at 128 kHz
    (1.28 M samples), first-order hold (``benchmarks/forced_response_14dof.py``);
    the linear path, which the engine should leave alone.
``clutch_exact``, ``clutch_dop853``
    Crowther's 0.4 s clutch engagement with stick-slip and ring-pinion lash,
    events located (``benchmarks/clutch_engagement.py``): the fixed-grid exact
    integrator at ``dt`` = 1e-5 s, and the Runge-Kutta one (DOP853, rtol 1e-8).
``diagnosis_serial``
    The serial work of ``benchmarks/diagnosis_speed.py``: a 10 s tip-in
    record with hidden driveshaft lash (seed 1, made by the fits' own simulator
    in both versions), the baseline calibration and the refit of each of the
    6 candidates both versions have, in one process.

Each child process first runs its workload once untimed (code generation,
compiled laws; each version has its own code cache; the diagnosis, minutes
long, skips this: its generated code is cached on disk by the first child
of each version), then times a few runs and reports the best, in CPU time
of the process (``time.process_time``: on a shared machine the time a child
waits for a core is not counted; the elapsed time is reported too, as
``wall_seconds``, with its own ratio).  ``--repeat`` children per version
are run, alternating, and the best of them is compared.  Both versions run
with one BLAS thread.  Each child also reports a check of its answer (the
clutch's lock-up time, the largest output, the baseline's parameters), so
that the two versions are seen to compute the same thing.

Usage::

    python benchmarks/engine_side_by_side.py [--repeat 3] [--repeat-diagnosis 1] [--only ...]

Run from a git checkout (the base code comes from its history).  The
figures in the README come from this script's output (``--output``) in
``benchmarks/results/engine_side_by_side_r3.jsonl`` and
``benchmarks/results/engine_side_by_side_diagnosis.jsonl``.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASE_COMMIT = "6be4593"
WORKLOADS = ("forced_response", "clutch_exact", "clutch_dop853", "diagnosis_serial")
INNER = {"forced_response": 3, "clutch_exact": 5, "clutch_dop853": 3, "diagnosis_serial": 1}
#: Workloads run once untimed first; the diagnosis (minutes on a loaded machine) is timed
#: from its first run, code generation cached on disk by the first child of each version.
WARM_UP = {
    "forced_response": True,
    "clutch_exact": True,
    "clutch_dop853": True,
    "diagnosis_serial": False,
}


# -- the workloads (run in a child process, against either version) ----------------------


def workload(name):
    """Return ``(function, check)``: the timed call and a summary of its answer."""
    if name == "forced_response":
        return _forced_response()
    if name.startswith("clutch_"):
        return _clutch(name)
    if name == "diagnosis_serial":
        return _diagnosis()
    raise SystemExit(f"unknown workload {name!r} (known: {', '.join(WORKLOADS)})")


def _forced_response():
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import numpy as np
    from forced_response_14dof import OUTPUTS, cylinder_torques

    from nvhlib.linear.response import forced_response
    from nvhlib.papers.nickmehr2011 import driveline

    t = np.arange(1_280_000) / 128e3
    u = cylinder_torques(t)
    ss = driveline("appendix").state_space(OUTPUTS)

    def run():
        return forced_response(ss, t, u, hold="foh").outputs

    return run, lambda y: {"max_abs_output": float(np.abs(y).max())}


def _clutch(name):
    from nvhlib.papers import crowther2004 as paper

    sysm = paper.system()
    q0, v0, modes = paper.initial_state()
    inputs = paper.engagement_inputs()
    options = {"method": "exact", "dt": 1e-5} if name == "clutch_exact" else {"rtol": 1e-8}

    def run():
        return sysm.simulate((0.0, 0.4), inputs, q0, v0, modes, **options)

    def check(res):
        lock = [e.time for e in res.events_of("clutch") if e.to_mode == "stuck"]
        return {"events": len(res.events), "lock_up_s": round(lock[0], 9) if lock else None}

    return run, check


def _refit_function():
    """``refit(scenario, record, candidate=None, start=None)`` in either version."""
    try:  # current: the public refit
        from nvhlib.identification.refit import refit

        return lambda sc, rec, cand=None, start=None: refit(sc, rec, cand, start=start)
    except ImportError:  # before the engine there was only the diagnosis's worker
        from nvhlib.identification.diagnosis import _refit, _task

        return lambda sc, rec, cand=None, start=None: _refit(_task(sc, rec, [], cand, 0.6, start))


def _diagnosis():
    from nvhlib.identification.scenarios import get_scenario
    from nvhlib.identification.synthetic import make_record

    try:  # current
        from nvhlib.sweep import single_thread_blas
    except ImportError:  # before the engine
        from nvhlib.nonlinear.piecewise import single_thread_blas
    single_thread_blas()
    sc = get_scenario("tipin_shuffle")
    hidden = [("gear_lash", "driveshaft")]
    try:  # current: the record made by the fits' own simulator, as before the engine
        rec = make_record(sc, hidden, time=10.0, seed=1, engine="fitting")
    except TypeError:  # before the engine: duration=, one simulator
        rec = make_record(sc, hidden, duration=10.0, seed=1)
    # the six candidates both versions have (the smooth cubic stiffness came later)
    candidates = [c for c in sc.candidates if c[0] not in ("none", "cubic_stiffness")]

    def values(fit):
        return fit["values"] if isinstance(fit, dict) else fit.values

    refit = _refit_function()

    def run():
        base = refit(sc, rec)
        for cand in candidates:
            refit(sc, rec, cand, start=values(base))
        return base

    def check(base):
        return {
            "candidates": len(candidates),
            "baseline": {k: float(f"{v:.4g}") for k, v in sorted(values(base).items())},
        }

    return run, check


def child(name, inner):
    """Run one workload: once untimed, then ``inner`` timed runs; print one JSON line."""
    import nvhlib

    func, check = workload(name)
    if WARM_UP[name]:
        func()  # code generation and compiled laws, outside the timing
    best = wall = float("inf")
    for _ in range(inner):
        t0, c0 = time.perf_counter(), time.process_time()
        out = func()
        best = min(best, time.process_time() - c0)
        wall = min(wall, time.perf_counter() - t0)
    row = {"seconds": best, "wall_seconds": wall, "nvhlib": nvhlib.__file__, "check": check(out)}
    print(json.dumps(row))


# -- the side-by-side run (parent process) -------------------------------------------------


def base_tree(commit=BASE_COMMIT):
    """Extract ``src/`` and ``data/`` of ``commit`` into a temporary folder (once)."""
    folder = Path(tempfile.gettempdir()) / f"nvhlib-bench-base-{commit}"
    if not (folder / "src" / "nvhlib" / "__init__.py").exists():
        folder.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(
            ["git", "-C", str(ROOT), "archive", "--format=tar", commit, "src", "data"],
            check=True,
            capture_output=True,
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    return folder


def run_child(tree, label, name, inner):
    env = dict(os.environ)
    env.update(
        {
            "PYTHONPATH": str(tree / "src"),
            "NVHLIB_DATA": str(tree / "data"),
            "NVHLIB_CACHE_DIR": str(Path(tempfile.gettempdir()) / f"nvhlib-bench-cache-{label}"),
            "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
            "PYTHONHASHSEED": "0",
            "MPLBACKEND": "Agg",
        }
    )
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", name, "--inner", str(inner)]
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=str(tree))
    if done.returncode:
        raise SystemExit(f"{label} {name} failed:\n{done.stderr[-3000:]}")
    row = json.loads(done.stdout.strip().splitlines()[-1])
    if not Path(row["nvhlib"]).resolve().is_relative_to((tree / "src").resolve()):
        raise SystemExit(f"{label} {name} imported nvhlib from {row['nvhlib']}, not {tree}")
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="child processes per version")
    parser.add_argument(
        "--repeat-diagnosis", type=int, default=1, help="child processes per version, diagnosis"
    )
    parser.add_argument("--only", nargs="+", choices=WORKLOADS, default=list(WORKLOADS))
    parser.add_argument("--output", type=Path, help="also write the JSON lines to this file")
    parser.add_argument("--child", choices=WORKLOADS, help=argparse.SUPPRESS)
    parser.add_argument("--inner", type=int, default=1, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.child, args.inner)
        return
    trees = {"base": base_tree(), "current": ROOT}
    out = None
    if args.output:  # written line by line, so that an interrupted run keeps what it measured
        args.output.parent.mkdir(parents=True, exist_ok=True)
        out = args.output.open("w", encoding="utf-8")

    def emit(row):
        text = json.dumps(row)
        print(text, flush=True)
        if out is not None:
            out.write(text + "\n")
            out.flush()

    emit(
        {
            "base_commit": BASE_COMMIT,
            "current": _describe(),
            "repeat": args.repeat,
            "repeat_diagnosis": args.repeat_diagnosis,
            "load_average": os.getloadavg()[0],
            "seconds": "process CPU time of the child (best run); wall_seconds: elapsed",
        }
    )
    best, walls = {}, {}
    for name in args.only:
        repeat = args.repeat_diagnosis if name == "diagnosis_serial" else args.repeat
        for r in range(repeat):
            order = ("base", "current") if r % 2 == 0 else ("current", "base")
            for label in order:
                row = run_child(trees[label], label, name, INNER[name])
                emit({"workload": name, "version": label, "run": r, **row, "nvhlib": None})
                key = (name, label)
                best[key] = min(best.get(key, row), row, key=lambda x: x["seconds"])
                walls.setdefault(key, []).append(row)
        b, c = best[name, "base"], best[name, "current"]
        wall_b = min(r["wall_seconds"] for r in walls[name, "base"])
        wall_c = min(r["wall_seconds"] for r in walls[name, "current"])
        emit(
            {
                "summary": name,
                "base_s": round(b["seconds"], 4),
                "current_s": round(c["seconds"], 4),
                "ratio_base_over_current": round(b["seconds"] / c["seconds"], 2),
                "wall_base_s": round(wall_b, 4),
                "wall_current_s": round(wall_c, 4),
                "wall_ratio_base_over_current": round(wall_b / wall_c, 2),
                "same_check": b["check"] == c["check"],
                "check_base": b["check"],
                "check_current": c["check"],
            }
        )
    if out is not None:
        out.close()


def _describe():
    rev = subprocess.run(
        ["git", "-C", str(ROOT), "describe", "--always", "--dirty"],
        capture_output=True,
        text=True,
    )
    return rev.stdout.strip() or "unknown"


if __name__ == "__main__":
    main()
