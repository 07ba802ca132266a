"""dgplot: the helpers the result scripts (scripts/*.py) share: atomic result files and provenance
(files), the compact run series series.h5 (series), the study manifests (manifest), a run's scene values
and records (scene) and chart layout (charts). Not the `diskgrav` Python module: that name is kept for
the solvers' bindings."""
