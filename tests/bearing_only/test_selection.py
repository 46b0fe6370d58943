"""CRITIC + TOPSIS and the two-stage rule on hand-computed cases."""

import numpy as np
import pytest

from problems.bearing_only.selection import choose, critic_weights, min_f1_choice, tcm_choice, topsis_closeness


def test_asymmetric_three_point_front_by_hand():
    # F = [[0, 2], [1, 1], [3, 0]]
    # z1 = [1, 2/3, 0], z2 = [0, 1/2, 1]; sigma1 = sqrt(14)/9, sigma2 = 1/sqrt(6);
    # cov(z1, z2) = -1/6 so r = -1.5 sqrt(6/14) = -0.981981; C_j = sigma_j (1 - r);
    # w = [0.504546, 0.495454]
    F = np.array([[0.0, 2.0], [1.0, 1.0], [3.0, 0.0]])
    w = critic_weights(F)
    assert w == pytest.approx([0.504546, 0.495454], abs=1e-6)
    # n1 = [0, 1, 3]/sqrt(10), n2 = [2, 1, 0]/sqrt(5); v = w n; A+ = [0, 0], A- = [0.478654, 0.443150]
    # D+ = [0.443150, 0.273042, 0.478654], D- = [0.478654, 0.388487, 0.443150]
    closeness = topsis_closeness(F, w)
    assert closeness == pytest.approx([0.519260, 0.587257, 0.480740], abs=1e-5)
    assert tcm_choice(F) == 1


def test_symmetric_front_gives_equal_weights_and_the_knee():
    # F = [[1, 4], [2, 2], [4, 1]]: the z columns have equal spread, so w = [1/2, 1/2];
    # v = F / (2 sqrt(21)); the middle member has D+ = sqrt(2)/(2 sqrt 21), D- = 2 sqrt(2)/(2 sqrt 21): 2/3
    F = np.array([[1.0, 4.0], [2.0, 2.0], [4.0, 1.0]])
    assert critic_weights(F) == pytest.approx([0.5, 0.5])
    assert topsis_closeness(F, np.array([0.5, 0.5])) == pytest.approx([0.5, 2 / 3, 0.5])
    assert tcm_choice(F) == 1


def test_one_point_front_is_its_own_choice():
    F = np.array([[3.0, 0.2]])
    assert tcm_choice(F) == 0
    assert critic_weights(F) == pytest.approx([0.5, 0.5])
    choice = choose(F, np.array([[-1.0, -1.0]]), planner_range=100.0, r_switch=300.0)
    assert (choice.index, choice.chosen_by, choice.feasible) == (0, "single", True)


def test_constant_column_gives_equal_weights_and_ranks_by_the_other():
    F = np.array([[3.0, 5.0], [1.0, 5.0], [2.0, 5.0]])
    assert critic_weights(F) == pytest.approx([0.5, 0.5])
    # the constant column adds the same to every distance: closeness follows f1 alone, best = smallest
    closeness = topsis_closeness(F, critic_weights(F))
    assert closeness == pytest.approx([0.0, 1.0, 0.5])
    assert tcm_choice(F) == 1


def test_zero_column_does_not_divide_by_zero():
    F = np.array([[0.0, 1.0], [0.0, 2.0]])
    closeness = topsis_closeness(F, np.array([0.5, 0.5]))
    assert np.all(np.isfinite(closeness)) and tcm_choice(F) == 0


def test_two_stage_switches_at_r_switch():
    F = np.array([[0.0, 2.0], [1.0, 1.0], [3.0, 0.0]])
    G = -np.ones((3, 2))
    far = choose(F, G, planner_range=301.0, r_switch=300.0)
    near = choose(F, G, planner_range=299.0, r_switch=300.0)
    assert (far.index, far.chosen_by) == (0, "min_f1")
    assert (near.index, near.chosen_by) == (1, "tcm")
    assert choose(F, G, 1000.0, 300.0, selection="tcm").index == 1
    assert choose(F, G, 10.0, 300.0, selection="min_f1").index == 0


def test_min_f1_breaks_ties_by_f2():
    assert min_f1_choice(np.array([[1.0, 3.0], [1.0, 2.0], [2.0, 0.0]])) == 1


def test_infeasible_members_are_dropped_and_least_violation_is_the_fallback():
    F = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.5], [5.0, 5.0]])
    G = np.array([[1.0, -1.0], [-1.0, -1.0], [-1.0, -1.0], [-1.0, -1.0]])
    choice = choose(F, G, planner_range=100.0, r_switch=300.0)
    # the infeasible (0, 0) is ignored and (5, 5) is dominated: the TCM runs on members 1 and 2
    assert set(choice.candidates) == {1, 2} and choice.feasible and choice.index in (1, 2)
    G_bad = np.array([[3.0, 0.0], [0.5, 0.2], [2.0, -1.0], [0.1, 9.0]])
    fallback = choose(F, G_bad, planner_range=100.0, r_switch=300.0)
    assert (fallback.index, fallback.chosen_by, fallback.feasible) == (1, "fallback", False)
