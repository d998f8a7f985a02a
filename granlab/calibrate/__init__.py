"""Parameter identification: CMA-ES on normalised parameters against experiments.

objective ⟂ optimiser ⟂ executor: :mod:`.schema` (config), :mod:`.objective`
(candidate -> objective), :mod:`.engine` (CMA-ES ask/tell, checkpoints),
:mod:`.executor` (serial, local processes, Dask), :mod:`.outputs`, :mod:`.session`.
"""
