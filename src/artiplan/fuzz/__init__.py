"""The fuzz suite: mutate a seed corpus and run the real ``artiplan validate`` and
``artiplan solve`` on it, failing on crashes, hangs, undocumented exits, long messages,
invalid plans and partial output (docs/how-to/fuzz.md; ``artiplan fuzz``, ``make fuzz``).

Passes, one module each: :mod:`~artiplan.fuzz.corpus` (the seeds),
:mod:`~artiplan.fuzz.mutations` (what is done to them), :mod:`~artiplan.fuzz.strategies`
(the ``hypothesis`` strategy that draws the cases), :mod:`~artiplan.fuzz.oracle` (one case
run and judged) and :mod:`~artiplan.fuzz.runner` (the parallel run and its report).
"""
