"""The public refit is the diagnosis's unit of work: the same numbers, and its inputs checked."""

import pytest

from nvhlib.identification.diagnosis import diagnose
from nvhlib.identification.refit import MIN_HELDOUT_SAMPLES, refit
from nvhlib.identification.scenarios import get_scenario
from nvhlib.identification.synthetic import make_record

CANDIDATE = ("cubic_stiffness", "suspension")


@pytest.fixture(scope="module")
def case():
    sc = get_scenario("quarter_car")
    rec = make_record(sc, [CANDIDATE], time=2.0, noise=0.02, perturb=0.3, seed=5)
    return sc, rec


def test_refit_gives_the_numbers_of_the_diagnosis(case):
    sc, rec = case
    d = diagnose(sc, rec, candidates=[CANDIDATE], processes=1, progress=False)
    base = refit(sc, rec)
    assert base.values == d.baseline.values
    assert base.result.heldout_error == d.baseline.heldout_error
    fit = refit(sc, rec, CANDIDATE, start=base.values)
    ranked = {c.effect: c for c in d.candidates}[CANDIDATE[0]]
    assert fit.result.site == CANDIDATE[1] and fit.values == ranked.values
    assert (fit.result.heldout_error, fit.result.bic) == (ranked.heldout_error, ranked.bic)
    assert fit.result.parameters == ranked.parameters


def test_refit_refuses_a_train_fraction_that_leaves_too_little_to_score(case):
    sc, rec = case
    too_much = 1.0 - (MIN_HELDOUT_SAMPLES - 1) / len(rec.time)
    with pytest.raises(ValueError, match=r"train_fraction 0\.\d+ of a \d+-sample record"):
        refit(sc, rec, train_fraction=too_much)
