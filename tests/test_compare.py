"""Metrics and residual tests of nvhlib.identification.compare against known answers."""

import numpy as np
import pytest

from nvhlib.identification.calibration import build_problem
from nvhlib.identification.compare import compare, nrmse
from nvhlib.identification.scenarios import get_scenario
from nvhlib.identification.synthetic import make_record
from nvhlib.identification.timescales import mode_bands


def test_nrmse_known_answer():
    y = np.sin(np.linspace(0, 20 * np.pi, 2000, endpoint=False))  # zero mean
    assert nrmse(y, 0.8 * y) == pytest.approx(0.2, rel=1e-12)
    assert nrmse(y, y) == 0.0


def test_nominal_model_on_its_own_noise_free_record_is_exact():
    sc = get_scenario("quarter_car")
    rec = make_record(sc, [], time=3.0, noise=0.0, perturb=0.0, seed=1)
    c = compare(build_problem(sc, rec))
    # the record uses 16 sub-steps, the linear comparison the exact modal solution
    assert c.error() < 1e-6
    m = c.metrics()
    assert m["a_b"]["fit_percent"] > 99.999


def test_white_noise_residual_passes_whiteness_and_lash_fails():
    sc = get_scenario("tipin_shuffle")
    rec = make_record(sc, [], time=5.0, noise=0.05, perturb=0.0, seed=2)
    tests = compare(build_problem(sc, rec)).residual_tests()
    # 20 lags, 95 % band: at least 80 % inside for white noise (binomial 5th percentile ~ 85 %)
    assert all(t["whiteness"] >= 0.8 for t in tests.values())
    rec = make_record(sc, [("gear_lash", "driveshaft")], time=5.0, noise=0.02, perturb=0.0, seed=2)
    c = compare(build_problem(sc, rec))
    tests = c.residual_tests()
    # the powertrain accelerometer reads noise only: both engines are grounded
    assert tests["a_pt"]["whiteness"] >= 0.8
    assert all(t["whiteness"] < 0.5 for ch, t in tests.items() if ch != "a_pt")
    starts, share = c.windows(0.2)
    assert share.sum() == pytest.approx(1.0)
    assert "driveshaft" in c.twists


@pytest.mark.parametrize("scale", [1e-2, 1.0, 300.0])
def test_spectral_bands_follow_the_model_at_any_scale(scale):
    """A machine 300 times faster (a servo) gets the bands 300 times higher: one per mode."""
    car = mode_bands([0.0, 3.5, 10.0, 12.0], duration=5.0, fs=200.0)
    scaled = mode_bands([0.0, 3.5 * scale, 10.0 * scale, 12.0 * scale], 5.0 / scale, 200.0 * scale)
    assert len(car) == 3 and car[0][0] == pytest.approx(0.2) and car[-1][1] == 100.0
    assert np.allclose(np.array(scaled) / scale, car, rtol=1e-12)
    for (lo, hi), f in zip(car, (3.5, 10.0, 12.0), strict=True):
        assert lo < f < hi  # each band holds its mode


def test_residual_windows_default_to_a_period_of_the_lowest_mode():
    sc = get_scenario("tipin_shuffle")
    rec = make_record(sc, [], time=3.0, noise=0.02, perturb=0.0, seed=2)
    c = compare(build_problem(sc, rec))
    starts, _share = c.windows()
    f1 = min(f for f in c.natural_frequencies if f > 1 / 3.0)
    assert starts[1] - starts[0] == pytest.approx(1 / f1, abs=1 / c.fs)
