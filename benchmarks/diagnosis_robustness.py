"""Robustness table (noise levels) and confusion matrix (hidden effects) of the diagnosis.

For every scenario and every hidden effect it lists (and ``none``), seeded
synthetic records are made by the independent reference simulator
(:func:`nvhlib.identification.synthetic.make_record`'s default: its own laws and
located events, started in steady state under the excitation's initial load) at
output noise levels 0, 1, 2, 5 and 10 % of each channel's standard deviation
(free parameters perturbed by up to +-30 %, effect parameters within
exp(+-0.25) of nominal) and diagnosed with every candidate of the scenario.
Seven more rows hide a law whose *form* differs from the candidate's
(:data:`nvhlib.identification.synthetic.LAW_FORMS`: a lash whose contact damping
may pull, friction with a breakaway 1.5 x its sliding level, a smooth cubic
hardening where the knee candidate has a knee); for the cubic law a claim of
either stiffening candidate counts as right.  The table gives, per row and
noise level, the share of records whose verdict is right (``none``: an empty
verdict); the confusion matrix (rows hidden, columns claimed) pools all noise
levels.

Reduced size, so that it runs in minutes on two cores: the stored run uses two
seeds per cell (each cell is then 0, 50 or 100 %), records of 4 s for the
drivelines and 5 s for the quarter car (the test suite's lengths).  All
diagnoses run in one batch (:func:`nvhlib.identification.diagnosis.diagnose_many`,
two processes).

Run::

    python benchmarks/diagnosis_robustness.py --seeds 2 \\
        --out data/diagnosis/robustness.json

It prints the table and writes ``--out`` (JSON: command, settings, date,
per-record outcomes, table, confusion, printed text) and a Markdown table
next to it (same stem, ``.md``).
"""

import argparse
import datetime
import json
import sys
from collections import Counter
from pathlib import Path

from nvhlib.identification.diagnosis import diagnose_many
from nvhlib.identification.scenarios import SCENARIOS
from nvhlib.identification.synthetic import make_record
from nvhlib.sweep import sweep

NOISE = (0.0, 0.01, 0.02, 0.05, 0.10)
#: Truths whose law differs in form from every candidate's or from the named
#: effect's (nvhlib.identification.synthetic.LAW_FORMS): scenario, effect, site,
#: form, and the claims that count as right (a cubic hardening is a stiffening
#: spring: the knee candidate or the smooth cubic one).
STIFFENING = ("nonlinear_stiffness", "cubic_stiffness")
FORMS = [
    ("tipin_shuffle", "gear_lash", "driveshaft", "pulling_contact", ("gear_lash",)),
    ("tipin_shuffle", "coulomb_friction", "clutch_damper", "stiction", ("coulomb_friction",)),
    (
        "tipin_shuffle",
        "nonlinear_stiffness",
        "clutch_damper",
        "cubic",
        STIFFENING,
    ),
    ("clutch_stickslip", "gear_lash", "driveshaft", "pulling_contact", ("gear_lash",)),
    (
        "clutch_stickslip",
        "nonlinear_stiffness",
        "driveshaft",
        "cubic",
        STIFFENING,
    ),
    ("quarter_car", "coulomb_friction", "suspension", "stiction", ("coulomb_friction",)),
    (
        "quarter_car",
        "nonlinear_stiffness",
        "suspension",
        "cubic",
        STIFFENING,
    ),
]
#: Record length per scenario [s] (as in tests/test_diagnosis.py).
DURATION = {"tipin_shuffle": 4.0, "clutch_stickslip": 4.0, "quarter_car": 5.0}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=1, help="records per cell")
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--out", type=Path, default=None, help="JSON file to write")
    args = ap.parse_args(argv)
    rows = [(n, e, s, None, (e,)) for n, sc in SCENARIOS.items() for e, s in sc.candidates]
    rows += FORMS
    meta = [(row, noise, 100 + k) for row in rows for noise in NOISE for k in range(args.seeds)]
    # the records in parallel too: the reference takes seconds per record
    recs = sweep(_record, meta, processes=args.processes, progress=False, chunksize=1)
    jobs = [
        {"scenario": SCENARIOS[m[0][0]], "measurement": r} for m, r in zip(meta, recs, strict=True)
    ]
    results = diagnose_many(jobs, processes=args.processes, progress=False)
    records = []
    for ((name, effect, site, form, right), noise, seed), d in zip(meta, results, strict=True):
        claimed = d.verdict[0] if d.verdict else "none"
        records.append(
            {
                "scenario": name,
                "hidden": _label(effect, form),
                "site": site,
                "form": form,
                "noise": noise,
                "seed": seed,
                "claimed": claimed,
                "kind": d.kind,
                "best": d.best.effect,
                "best_gain": round(d.best.improvement, 4),
                "correct": claimed in right,
            }
        )
    table = []
    for name, effect, site, form, right in rows:
        label = _label(effect, form)
        cells = []
        for noise in NOISE:
            sel = [
                r
                for r in records
                if (r["scenario"], r["hidden"], r["noise"]) == (name, label, noise)
            ]
            cells.append(sum(r["correct"] for r in sel) / len(sel))
        table.append(
            {
                "scenario": name,
                "hidden": label,
                "site": site,
                "form": form,
                "right_claims": list(right),
                "correct_share": cells,
            }
        )
    confusion = Counter((f"{r['scenario']}:{r['hidden']}", r["claimed"]) for r in records)
    lines = [f"{'hidden effect':<52}" + "".join(f"{100 * n:>6.0f}%" for n in NOISE)]
    for row in table:
        lines.append(
            f"{row['scenario'] + ':' + row['hidden']:<52}"
            + "".join(f"{100 * c:>6.0f}%" for c in row["correct_share"])
        )
    lines.append("")
    lines.append("confusion, all noise levels (hidden -> claimed: count)")
    for (hid, cl), n in sorted(confusion.items()):
        lines.append(f"  {hid:<52} -> {cl:<26} {n}")
    text = "\n".join(lines)
    print(text, flush=True)
    if args.out:
        doc = {
            "command": "python benchmarks/diagnosis_robustness.py "
            + " ".join(argv or sys.argv[1:]),
            "produced": datetime.date.today().isoformat(),
            "settings": {
                "noise_levels": list(NOISE),
                "seeds_per_cell": args.seeds,
                "first_seed": 100,
                "duration_s": DURATION,
                "perturbation_relative": 0.3,
                "effect_spread_log": 0.25,
                "train_fraction": 0.6,
                "threshold": 0.1,
            },
            "table": table,
            "confusion": [
                {"hidden": h, "claimed": c, "count": n} for (h, c), n in sorted(confusion.items())
            ],
            "records": records,
            "printed": text,
        }
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(doc, indent=1) + "\n")
        md = [
            "| scenario | hidden effect | " + " | ".join(f"{100 * n:.0f} %" for n in NOISE) + " |",
            "|---|---|" + "---|" * len(NOISE),
        ]
        for row in table:
            md.append(
                f"| {row['scenario']} | {row['hidden']} | "
                + " | ".join(f"{100 * c:.0f} %" for c in row["correct_share"])
                + " |"
            )
        args.out.with_suffix(".md").write_text(
            f"Share of records whose verdict is the hidden effect ({args.seeds} seed(s) per "
            f"cell), produced {doc['produced']} by `{doc['command']}`.\n\n" + "\n".join(md) + "\n"
        )


def _record(item):
    """The seeded record of one table cell (top level: runs in worker processes)."""
    (name, effect, site, form, _right), noise, seed = item
    hidden = [] if effect == "none" else [(effect, site)]
    forms = {effect: form} if form else None
    return make_record(
        SCENARIOS[name], hidden, time=DURATION[name], noise=noise, seed=seed, forms=forms
    )


def _label(effect, form):
    """Row label: the effect, and the form of its true law where it differs."""
    return f"{effect} ({form} law)" if form else effect


if __name__ == "__main__":
    main()
