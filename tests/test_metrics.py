"""Indicators on hand-computed sets."""

import numpy as np
import pytest

from harness.indicators.metrics import INDICATOR_INFO, front_quality, gd_mean, generational_distance, hypervolume, igd_mean, inverted_generational_distance, igd_plus

REFERENCE = np.array([[0.0, 1.0], [0.5, 0.5], [1.0, 0.0]])
OBTAINED = np.array([[0.0, 2.0], [1.0, 0.5]])  # distances to the reference: 1.0 and 0.5


def test_paper_forms_are_root_sum_of_squares_over_n():
    assert generational_distance(OBTAINED, REFERENCE) == pytest.approx(np.sqrt(1.0**2 + 0.5**2) / 2)
    # from each reference point to the closest obtained: 1.0, 0.5, 0.5
    assert inverted_generational_distance(OBTAINED, REFERENCE) == pytest.approx(np.sqrt(1.0 + 0.25 + 0.25) / 3)


def test_mean_forms_differ_from_paper_forms():
    assert gd_mean(OBTAINED, REFERENCE) == pytest.approx(0.75)
    assert igd_mean(OBTAINED, REFERENCE) == pytest.approx(2.0 / 3)
    assert gd_mean(OBTAINED, REFERENCE) != pytest.approx(generational_distance(OBTAINED, REFERENCE))


def test_igd_plus_and_hypervolume_on_a_known_case():
    assert igd_plus(REFERENCE, REFERENCE) == pytest.approx(0.0)
    assert hypervolume(np.array([[0.5, 0.5]]), np.array([1.0, 1.0])) == pytest.approx(0.25)
    assert hypervolume(np.array([[2.0, 2.0]]), np.array([1.0, 1.0])) == 0.0


def test_front_quality_of_the_reference_itself_is_perfect():
    quality = front_quality(REFERENCE, REFERENCE)
    assert quality["gd"] == quality["igd"] == 0.0
    assert quality["hv_ratio"] == pytest.approx(1.0)


def test_indicator_directions_are_declared():
    assert {name: info.direction for name, info in INDICATOR_INFO.items()} == {
        "gd": "min", "igd": "min", "gd_mean": "min", "igd_mean": "min", "igd_plus": "min", "hv": "max", "hv_ratio": "max",
    }
