"""Bearing-only tracking of a constant-velocity target with a biased sensor: ``problem=bearing_tracking``; the model:
docs/bearing_tracking.md. The stationary loop's pieces (:mod:`problems.bearing_only`) are reused where they carry
over; one module per concept that changes:

- :mod:`.motion`: the constant-velocity transition ``F(T)``, the white-noise-acceleration ``Q(T)``, the true track.
- :mod:`.ekf`: the EKF on ``[x, y, v_x, v_y, b]``.
- :mod:`.crlb`: the posterior Cramer-Rao bound with process noise.
- :mod:`.step_problem`: the per-step problem in the target's frame, its CBF and relative geometry.
- :mod:`.metrics`: what an episode reports, and the declarations.
- :mod:`.episode`: the loop (:class:`.episode.BearingTrackingProblem`).
- :mod:`.figures`: the run figure.
"""
