"""The bearing-only target localization closed loop of Peng et al. (2024), Figure 7; the model: docs/model.md.

One module per concept:

- :mod:`.geometry`: angle wrapping, bearing, range and separation angle.
- :mod:`.kinematics`: the unicycle step (exact zero-order hold; forward Euler as a switch).
- :mod:`.measurement`: the biased, noisy bearing.
- :mod:`.ekf`: the extended Kalman filter on ``[x_t, y_t, b]``.
- :mod:`.cbf`: the observability control barrier function and its margin.
- :mod:`.step_problem`: the per-step multi-objective problem every optimizer sees.
- :mod:`.reference_front`: the dense-grid reference Pareto front of a step problem.
- :mod:`.selection`: choosing the applied control from an optimizer's front (min f1, CRITIC + TOPSIS).
- :mod:`.observability`: rank and condition number of the observability matrices.
- :mod:`.crlb`: the posterior Cramer-Rao bound along the flown trajectory.
- :mod:`.loop_config`: the configuration keys this loop shares with :mod:`problems.bearing_tracking`.
- :mod:`.episode`: the closed loop, its metrics and trace (:class:`BearingOnlyProblem`).
- :mod:`.figures`: the paper's Figure 8 panels drawn from a run's trace.
"""
