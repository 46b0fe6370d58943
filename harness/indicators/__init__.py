"""Indicators: dominance filters, the front quality indicators, the statistical tests of the comparisons and the
standard test problems with their true fronts (what the conformance suite and the validation problems score with)."""
