"""Diagnosis on synthetic records with known hidden effects, made by the independent reference.

Every record is regenerated with a seeded generator
(:func:`nvhlib.identification.synthetic.make_record`, whose default simulator is
the independent reference, :mod:`nvhlib.identification.reference`: its own laws
and located events, absolute coordinates, started in steady state under the
excitation's initial load -- the tip-in and clutch records are logged in cruise
under 10 and 13 N m of engine torque): free parameters perturbed by up to +-30 %
from nominal, 2 % white noise, 200 Hz, 4 s long for the drivelines and 5 s for the
quarter car (its friction needs the longer record at seed 7); the first 60 %
calibrates, the rest scores.  The true effect must rank first among *all* the
scenario's candidates and be claimed, and its refit must recover the effect's
parameters within +-15 % (the issue's tolerance; the fits reach about 0-9 % at 2 %
noise), or within two of the fit's own standard deviations where the record
determines a parameter less well than +-7.5 % (there +-15 % is a coin toss from
record to record: on the tip-in record the knee spring's stiffness ratio has a
relative sigma of 18 % and the cubic hardening's k3 one of 29 %, the two parameters of
the 21 here that need this branch; benchmarks/knee_identifiability.py finds the ratio
within +-15 % on 6 of 8 such records, within two sigmas on all 8); a record without a hidden
effect must give an empty verdict.  On the tip-in records of the issue's list the
ladder must add the true effect and nothing else, and end within 1.5 x of the
held-out error of the true model on the same record.  Where the true law differs in form from the
candidate's (a lash whose contact damping may pull, stiction above the sliding
level, a smooth cubic hardening), the candidate of the same physics must still
rank first and be claimed.

Each case is diagnosed once, by the pytest-xdist worker that runs its tests (an
``xdist_group`` per case; ``make test`` distributes with ``--dist loadgroup``), or,
run serially, all cases in one batch whose candidate refits share a two-process
pool (:func:`nvhlib.identification.diagnosis.diagnose_many`).  The ladders reuse
the diagnosis of their record as their first step.
"""

import os
import sys
from dataclasses import replace

import pytest

from nvhlib.identification.compare import compare
from nvhlib.identification.diagnosis import diagnose_many, ladder
from nvhlib.identification.effects import get_effect
from nvhlib.identification.problem import build_problem
from nvhlib.identification.scenarios import SCENARIOS, get_scenario
from nvhlib.identification.synthetic import make_record

#: Record length per scenario [s].
DURATION = {"tipin_shuffle": 4.0, "clutch_stickslip": 4.0, "quarter_car": 5.0}
LADDER_HIDDEN = [("engine_mount_compliance", "T_e"), ("gear_lash", "driveshaft")]
#: The ladder's candidates: the two hidden effects and two that are not there.  The
#: same ladder with every candidate on the book's record (tipin_B) is chapter 09's, whose
#: assertions nbval checks; here the mechanism, at a third of its cost.
LADDER_CANDIDATES = [
    *LADDER_HIDDEN,
    ("nonlinear_stiffness", "clutch_damper"),
    ("coulomb_friction", "clutch_damper"),
]

HIDDEN = [(n, c) for n, sc in SCENARIOS.items() for c in sc.candidates if c[0] != "none"]
IDS = [f"{n}-{c[0]}" for n, c in HIDDEN]
#: Under pytest-xdist the workers already share the cores: refits run in the worker
#: itself (a pool per case would cost its start-up and oversubscribe the cores).
PROCESSES = 1 if os.environ.get("PYTEST_XDIST_WORKER") else 2


def _job(key):
    """Record and diagnosis job of one case: (scenario, hidden effect | "none" | "ladder")."""
    name, what = key
    sc = get_scenario(name)
    if what == "ladder":
        sc = _ladder_scenario()
        rec = make_record(sc, LADDER_HIDDEN, time=DURATION[name], seed=12)
    elif what == "none":
        rec = make_record(sc, [], time=DURATION[name], noise=0.02, perturb=0.3, seed=3)
    else:
        site = dict(sc.candidates)[what]
        rec = make_record(sc, [(what, site)], time=DURATION[name], noise=0.02, perturb=0.3, seed=7)
    return {"scenario": sc, "measurement": rec}


def _ladder_scenario():
    return replace(get_scenario("tipin_shuffle"), candidates=list(LADDER_CANDIDATES))


class _Cases:
    """Diagnoses of the module's cases, computed once.

    Run serially, the first request diagnoses every case the selected tests need
    (``wanted``) in one batch (the refits of all cases share one two-process
    pool).  Under pytest-xdist (``PYTEST_XDIST_WORKER`` set) the cases are
    spread over the workers, so each case is diagnosed when a test first asks
    for it.
    """

    KEYS = (
        [(n, c[0]) for n, c in HIDDEN]
        + [(n, "none") for n in sorted(SCENARIOS)]
        + [("tipin_shuffle", "ladder")]
    )

    def __init__(self, wanted):
        self.done = {}
        self.wanted = wanted
        self.batch = not os.environ.get("PYTEST_XDIST_WORKER")

    def __getitem__(self, key):
        if key not in self.done:
            keys = [k for k in self.KEYS if k not in self.done and k in self.wanted]
            keys = keys if self.batch and key in keys else [key]
            jobs = [_job(k) for k in keys]
            for k, job, d in zip(
                keys, jobs, diagnose_many(jobs, processes=PROCESSES, progress=False), strict=True
            ):
                self.done[k] = (job["measurement"], d)
        return self.done[key]


@pytest.fixture(scope="module")
def batch(request):
    """The module's diagnoses, keyed by (scenario, hidden effect | "none" | "ladder")."""
    return _Cases(_selected_cases(request.session.items))


def _selected_cases(items):
    """The cases the selected tests of this module ask for (``pytest -k`` runs only those)."""
    wanted = set()
    for item in items:
        if getattr(item, "module", None) is not sys.modules[__name__]:
            continue
        params = item.callspec.params if hasattr(item, "callspec") else {}
        if "hidden" in params:
            wanted.add((params["name"], params["hidden"][0]))
        elif "effect" in params and "form" not in params:
            wanted.add(("tipin_shuffle", params["effect"]))
        elif "name" in params:
            wanted.add((params["name"], "none"))
        elif item.originalname == "test_ladder_finds_two_hidden_effects":
            wanted.add(("tipin_shuffle", "ladder"))
    return wanted


# first in the module: the longest test, started first on a worker of pytest-xdist
def test_ladder_finds_two_hidden_effects(batch):
    rec, first = batch[("tipin_shuffle", "ladder")]
    lad = ladder(_ladder_scenario(), rec, processes=PROCESSES, progress=False, first=first)
    assert lad.steps[0] is first
    assert len(first.candidates) == len(LADDER_CANDIDATES) + 1  # and "none"
    assert sorted(lad.verdict) == sorted(h[0] for h in LADDER_HIDDEN)
    assert lad.errors[-1] < 0.5 * lad.errors[0]
    assert all(b < a for a, b in zip(lad.errors, lad.errors[1:], strict=False))


def _grouped(cases, key):
    """Parameters with an xdist group per case: the tests of one case share its worker."""
    return [pytest.param(*c, marks=pytest.mark.xdist_group(key(c))) for c in cases]


@pytest.mark.parametrize(
    ("name", "hidden"), _grouped(HIDDEN, lambda c: f"{c[0]}-{c[1][0]}"), ids=IDS
)
def test_hidden_effect_ranked_first_claimed_and_recovered(batch, name, hidden):
    # one test per case, so that under pytest-xdist no case is diagnosed by both workers
    sc = get_scenario(name)
    rec, d = batch[(name, hidden[0])]
    assert (d.best.effect, d.best.site) == hidden, str(d)
    assert d.verdict == [hidden[0]], str(d)
    fitted = {c.effect: c for c in d.candidates}[hidden[0]]
    truth = rec.metadata["synthetic"]["truth"]["parameters"]
    names = [p.name for p in get_effect(hidden[0]).apply(sc.model(), hidden[1])[1]]
    for pname in names:
        got, sigma = (fitted.parameters[pname][k] for k in ("value_si", "sigma_relative"))
        tolerance = max(0.15, 2 * sigma)
        assert got == pytest.approx(truth[pname], rel=tolerance), (pname, got, truth[pname], sigma)


#: The tip-in cases of the issue's list (the hardening spring is the knee spring at the
#: clutch damper, the scenario's candidate); ``none`` is the control.
UNDER_LOAD = ["gear_lash", "coulomb_friction", "nonlinear_stiffness", "tire_compliance", "none"]


@pytest.mark.parametrize(
    "effect",
    [pytest.param(e, marks=pytest.mark.xdist_group(f"tipin_shuffle-{e}")) for e in UNDER_LOAD],
)
def test_tipin_under_load_ladder_ends_near_the_true_model(batch, effect):
    """Started under load by the reference, the ladder adds the true effect and stops there.

    Its held-out error must come within 1.5 x of what the true model (the fitting
    model with the true effect, at the true parameters) gives on the same record:
    the fitted model may not be much worse than the truth itself.
    """
    sc = get_scenario("tipin_shuffle")
    rec, d = batch[("tipin_shuffle", effect)]
    how = rec.metadata["synthetic"]
    assert (how["engine"], how["start"]) == ("reference", "steady")
    op = how["operating_point"]  # logged in cruise, the engine torque carried through the lash
    assert op["initial_inputs"]["T_e"] > 0 and op["speeds"]["engine"] > 0, op
    lad = ladder(sc, rec, processes=PROCESSES, progress=False, first=d)
    hidden = [] if effect == "none" else [(effect, dict(sc.candidates)[effect])]
    assert lad.effects == hidden, str(lad)  # the right effect, and no false second claim
    true = build_problem(sc, rec, hidden, parameters=how["truth"]["parameters"])
    true_error = compare(true).error()
    assert lad.errors[-1] <= 1.5 * true_error, (lad.errors, true_error)


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=pytest.mark.xdist_group(f"{n}-none")) for n in sorted(SCENARIOS)]
)
def test_no_hidden_effect_gives_empty_verdict(batch, name):
    _rec, d = batch[(name, "none")]
    assert d.verdict == [], str(d)
    assert d.best.effect == "none" or not d.best.claimed


#: Truths whose law differs in form from the candidate's (synthetic.LAW_FORMS), on the
#: tip-in record: effect, site, form, the claims that are right.
FORM_CASES = [
    ("gear_lash", "driveshaft", "pulling_contact", {"gear_lash"}),
    ("coulomb_friction", "clutch_damper", "stiction", {"coulomb_friction"}),
    ("nonlinear_stiffness", "clutch_damper", "cubic", {"nonlinear_stiffness", "cubic_stiffness"}),
]


@pytest.mark.parametrize(
    ("effect", "site", "form", "right"),
    [pytest.param(*c, marks=pytest.mark.xdist_group(f"form-{c[2]}")) for c in FORM_CASES],
    ids=[c[2] for c in FORM_CASES],
)
def test_right_effect_found_when_the_true_law_differs_in_form(effect, site, form, right):
    """A lash whose contact damping may pull, stiction above the sliding level, a cubic
    hardening: the candidate of the same physics still ranks first and is claimed."""
    sc = get_scenario("tipin_shuffle")
    rec = make_record(sc, [(effect, site)], time=4.0, seed=100, forms={effect: form})
    assert rec.metadata["synthetic"]["truth"]["forms"] == {effect: form}
    (d,) = diagnose_many(
        [{"scenario": sc, "measurement": rec}], processes=PROCESSES, progress=False
    )
    assert d.best.effect in right and d.best.site == site, str(d)
    assert d.verdict == [d.best.effect], str(d)
