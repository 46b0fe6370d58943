"""Running: a job composed, validated, built, measured and recorded; the sweep around the jobs."""
