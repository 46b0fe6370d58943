"""Plane geometry of the UAV and the target: angle wrapping, bearing, range and separation angle.

Angles in radians, distances in metres. All functions broadcast over numpy arrays.
"""

from __future__ import annotations

import numpy as np

TWO_PI = 2.0 * np.pi


def wrap(angle):
    """Map an angle (rad) to ``[-pi, pi)``."""
    return np.mod(np.asarray(angle) + np.pi, TWO_PI) - np.pi


def bearing(x_from, y_from, x_to, y_to):
    """Bearing (rad, from the x-axis, counter-clockwise) of the point ``to`` seen from ``from``."""
    return np.arctan2(np.asarray(y_to) - y_from, np.asarray(x_to) - x_from)


def distance(x_from, y_from, x_to, y_to):
    """Euclidean distance (m) between two points."""
    return np.hypot(np.asarray(x_to) - x_from, np.asarray(y_to) - y_from)


def separation_angle(bearing_angle, heading):
    """Separation angle ``lambda = wrap(alpha - theta)`` (rad) between the line of sight and the heading.

    Positive when the target is to the left of the heading (counter-clockwise).
    """
    return wrap(np.asarray(bearing_angle) - heading)
