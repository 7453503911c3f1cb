"""Study: how well does a tip-in record determine the knee spring's stiffness ratio?

The knee spring (effect ``nonlinear_stiffness`` at the clutch damper) has two
parameters: the knee deflection and the second-stage/first-stage stiffness ratio
alpha.  On the records of the diagnosis tests (tip-in scenario, made by the
independent reference, started in steady state under 10 N m, free parameters
perturbed by up to +-30 %, the knee and ratio spread about their priors, 2 %
white noise, 200 Hz, the first 60 % calibrating) this runs the candidate's refit
exactly as the diagnosis does (the baseline calibration first, then the knee
candidate from there, with its multistart) for several seeds and record lengths,
and prints one JSON line per record: the relative error of each fitted effect
parameter against the truth and the fit's own relative standard deviation, the
fit's cost, and the cost and ratio error of the same local search started at the
truth (a lower cost there means the multistart stopped in another basin).

It answers whether a fixed +-15 % tolerance on alpha is a property of the
estimator or of the record: when the fit's sigma is itself about 15 %, no
estimator can promise +-15 % on every record, and the error should instead stay
within a few of its own sigmas.

Run: ``python benchmarks/knee_identifiability.py [--seeds 1 2 ...] [--lengths 4 5 6]``
(writes the lines to ``benchmarks/results/knee_identifiability.jsonl`` too).
"""

import argparse
import json
from pathlib import Path

import numpy as np

from nvhlib.identification.calibration import build_problem, calibrate
from nvhlib.identification.refit import refit
from nvhlib.identification.scenarios import get_scenario
from nvhlib.identification.synthetic import make_record
from nvhlib.sweep import sweep

EFFECT = ("nonlinear_stiffness", "clutch_damper")
EFFECT_ALPHA = "alpha_clutch_damper"
OUT = Path(__file__).resolve().parent / "results" / "knee_identifiability.jsonl"


def _cost(sc, rec, values):
    """Half the sum of squared residuals on the training window (the calibration's cost)."""
    r = build_problem(sc, rec, [EFFECT], parameters=values, train_fraction=0.6).residuals()
    return 0.5 * float(np.sum(r**2))


def one_record(point):
    """Refit the knee candidate on one record; errors and sigmas of its parameters."""
    sc = get_scenario("tipin_shuffle")
    rec = make_record(
        sc, [EFFECT], time=point["length"], noise=0.02, perturb=0.3, seed=point["seed"]
    )
    truth = rec.metadata["synthetic"]["truth"]["parameters"]
    base = refit(sc, rec)
    fit = refit(sc, rec, EFFECT, start=base.values)
    # the same local search started at the truth: a lower cost there means the
    # multistart stopped in another basin, not that the record cannot tell
    at_truth = calibrate(build_problem(sc, rec, [EFFECT], parameters=truth, train_fraction=0.6))
    row = {
        "length_s": point["length"],
        "seed": point["seed"],
        "cost": round(_cost(sc, rec, fit.values), 6),
        "cost_from_truth": round(at_truth.cost, 6),
        "alpha_from_truth_error": round(
            at_truth.estimates[EFFECT_ALPHA] / truth[EFFECT_ALPHA] - 1, 4
        ),
    }
    for name in ("knee_clutch_damper", "alpha_clutch_damper"):
        q = fit.result.parameters[name]
        row[name] = {
            "error": round(q["value_si"] / truth[name] - 1, 4),
            "sigma": round(q["sigma_relative"], 4),
            "identifiable": q["identifiable"],
        }
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(1, 9)))
    ap.add_argument("--lengths", type=float, nargs="+", default=[4.0, 5.0, 6.0])
    ap.add_argument("--processes", type=int, default=2)
    args = ap.parse_args()
    points = [{"length": L, "seed": s} for L in args.lengths for s in args.seeds]
    rows = sweep(one_record, points, processes=args.processes, progress=False, chunksize=1)
    lines = [json.dumps(row) for row in rows]
    for L in args.lengths:
        alpha = [r["alpha_clutch_damper"] for r in rows if r["length_s"] == L]
        within = sum(abs(a["error"]) <= 0.15 for a in alpha)
        two_sigma = sum(abs(a["error"]) <= 2 * a["sigma"] for a in alpha)
        rows_l = [r for r in rows if r["length_s"] == L]
        missed = [r["seed"] for r in rows_l if r["cost_from_truth"] < r["cost"] * (1 - 1e-3)]
        summary = {
            "length_s": L,
            "records": len(alpha),
            "alpha_within_15pct": within,
            "alpha_within_2_sigma": two_sigma,
            "median_sigma": sorted(a["sigma"] for a in alpha)[len(alpha) // 2],
            "seeds_where_a_search_from_the_truth_ends_lower": missed,
        }
        lines.append(json.dumps(summary))
    print("\n".join(lines))
    OUT.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
