"""Trade studies: a sweep of a base spec over the keys a designer varies.

- :mod:`evcalc.sweeps.model`: the sweep file (pydantic) and ``--vary`` / ``--set`` options;
- :mod:`evcalc.sweeps.plan`: the combinations, their validation and the chunks of work;
- :mod:`evcalc.sweeps.evaluate`: the chunk function (the pipeline, or the batch cycle check for
  designs the spec fixes), one row per design;
- :mod:`evcalc.sweeps.engine`: local processes or a Dask cluster, results streamed in order;
- :mod:`evcalc.sweeps.output`: CSV, JSON lines and Parquet writers;
- :mod:`evcalc.sweeps.pareto`: the objectives and the Pareto front.
"""
