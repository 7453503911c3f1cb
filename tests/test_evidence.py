"""Known answers for the diagnosis's evidence words: events counted once, windows that
follow the model, and words that say when the windows cannot tell."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nvhlib.identification.compare import Comparison
from nvhlib.identification.evidence import MAX_COVER, event_window, evidence, sign_changes
from nvhlib.identification.verdict import CandidateResult

FS = 1000.0


def _comparison(twist, residual, natural_frequencies):
    t = np.arange(twist.size) / FS
    measured = {"y": residual + 1.0 * np.sin(2 * np.pi * t)}  # the residual on a signal
    simulated = {"y": 1.0 * np.sin(2 * np.pi * t)}
    return Comparison(
        t, measured, simulated, {}, {"s": (twist, np.gradient(twist, t))},
        np.asarray(natural_frequencies, float), slice(None), {"y": "m/s^2"},
    )  # fmt: skip


def _candidate(effect):
    return CandidateResult(effect, "s", 0.05, 0.5, -50.0, {}, [], True, [], {}, 0.0, {}, {})


@given(
    cycles=st.integers(1, 8),
    ripple=st.floats(0.0, 0.04),
    ripple_hz=st.floats(20.0, 80.0),
)
@settings(max_examples=40, deadline=None)
def test_a_ripple_inside_the_band_adds_no_sign_change(cycles, ripple, ripple_hz):
    t = np.arange(0, cycles, 1 / FS) + 0.25  # starts at a crest: 2 changes per cycle
    x = np.sin(2 * np.pi * t) + ripple * np.sin(2 * np.pi * ripple_hz * t)
    assert sign_changes(x).size == 2 * cycles


@given(ripple=st.floats(0.2, 0.5))
@settings(max_examples=20, deadline=None)
def test_a_ripple_beyond_the_band_is_counted(ripple):
    t = np.arange(0, 1, 1 / FS)
    x = 0.001 + ripple * np.sin(2 * np.pi * 50 * t)  # about zero: every crossing counts
    assert sign_changes(x).size >= 90


@pytest.mark.parametrize(("f1", "after"), [(400.0, 0.0025), (4.0, 0.25), (0.5, 2.0)])
def test_the_event_window_is_a_period_of_the_lowest_ringing_mode(f1, after):
    before, got = event_window([0.0, f1, 3 * f1], duration=20.0)
    assert got == pytest.approx(after) and before == pytest.approx(0.1 * after)


def test_without_a_mode_ringing_within_the_record_the_window_is_a_twentieth_of_it():
    assert event_window([0.0, 0.01], duration=10.0) == pytest.approx((0.05, 0.5))


def test_lash_words_find_the_residual_after_the_torque_sign_changes():
    t = np.arange(0, 4, 1 / FS)
    twist = np.sin(2 * np.pi * 0.5 * t)  # 3 sign changes, at 1, 2 and 3 s
    residual = np.where((t % 1.0 < 0.25) & (t > 0.5), 1.0, 0.0)  # a 0.25 s burst after each
    words = evidence(_candidate("gear_lash"), _comparison(twist, residual, [4.0]), None, None)
    assert words[0].startswith("100 % of the residual energy lies from 0.025 s before to "), words
    assert "0.25 s after the 3 sign changes of the s torque (21 % of the record)" in words[0]


def test_dense_events_are_said_not_to_tell():
    t = np.arange(0, 2, 1 / FS)
    twist = np.sin(2 * np.pi * 3.0 * t)  # 12 changes, each followed for 0.5 s
    words = evidence(
        _candidate("gear_lash"), _comparison(twist, np.ones_like(t), [2.0]), None, None
    )
    cover = float(words[0].split(" cover ")[1].split(" %")[0])
    assert cover > 100 * MAX_COVER and words[0].endswith("does not tell here"), words


def test_clutch_words_find_the_residual_where_the_torque_is_largest():
    t = np.arange(0, 2, 1 / FS)
    twist = np.sin(2 * np.pi * 1.0 * t)
    residual = np.where(np.abs(twist) > np.quantile(np.abs(twist), 0.8), 1.0, 0.0)
    words = evidence(
        _candidate("clutch_stick_slip"), _comparison(twist, residual, [4.0]), None, None
    )
    assert words[0] == (
        "100 % of the residual energy lies in the 20 % of the record with the largest s torque"
    )


def test_a_residual_free_starting_model_gets_no_words_on_where_it_sits():
    t = np.arange(0, 2, 1 / FS)
    twist = np.sin(2 * np.pi * 1.0 * t)
    for effect in ("gear_lash", "clutch_stick_slip"):
        cmp_ = _comparison(twist, np.zeros_like(t), [4.0])
        words = evidence(_candidate(effect), cmp_, None, None)
        assert words[0].startswith("held-out error"), words  # no "nan %"
