"""Results: the record a job writes (:mod:`.records`), the archive's store (:mod:`.archive`), the result set of a
folder or an archive part (:mod:`.resultset`), arms (:mod:`.arms`) and Monte Carlo statistics (:mod:`.montecarlo`)."""
