"""The study of Peng et al. (2024) on the bearing-only problem: its reported values (``reported-results.csv``,
declared as the references ``peng2024-table2`` ... ``peng2024-table6``), its claims (:mod:`.claims`), the
runner of its experiments (:mod:`.study`, ``python -m harness.reproduce``), the ``REPRODUCTION.md`` writer
(:mod:`.reproduction`) and Figure 4 (:mod:`.heatmap`, ``python -m problems.bearing_only.paper.heatmap``)."""

from pathlib import Path

#: the repository's root, where ``--publish`` writes
REPO = Path(__file__).resolve().parents[3]
