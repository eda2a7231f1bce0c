"""Benchmarks of the log weights of eq. (16), the combination and the study; they print figures.

``python -m ftjam bench [--json]`` measures, in one run and on the same failure cases (branch
1, location A, ``c_t`` poses of the default workspace, ``K = 2 c_t`` cases):

``literal``
    Each entry ``f_{g,k}`` of ``G`` (eq. 15) from the definition of eq. (12): two
    determinants of the 6x6 parallel Jacobian ``J_a``, the second with the backup column of
    axis ``s_k`` in place of the jammed joint
    (:func:`ftjam.failure.fault_tolerance_ratio_det`). Timed on a random subsample of entries
    and extrapolated to the ``K^2`` entries that the log weights need.
``identity``
    The library's full path, :func:`ftjam.combination.log_weights`, with the chunking the
    study uses: ``f_{g,k} = |B_g . s_k| / d_g`` by the branch identity, all ``K^2`` entries.

It prints both times, the speed-up of the identity path over the literal one and the largest
relative disagreement between them (entry by entry on the subsample), and checks every
``log w_k`` against :func:`plain_log_weights`, an independent formulation (one ``log`` per
entry). It then times :func:`ftjam.combination.combine` at growing ``K`` on the same cases
(:func:`combine_scaling`): the literal path (extrapolated from the subsample's time per
entry), the full ``K x K`` path (measured up to :data:`FULL_MEASURED_K` cases, beyond that
extrapolated from :data:`FULL_SAMPLE_COLUMNS` columns of ``G``) and the exact pruned path
(measured, with its peak memory in a fresh process), how far they agree and how much the
pruning evaluated. The cases beyond ``2 c_t`` are turned copies of the sampled ones
(:func:`scaled_cases`), which are not real cases; so it then combines, side by
side (:func:`kinds_table`), three kinds of sets: real cases (the example's branch 1 at
location A, up to ``10**6`` cases from ``5 * 10**5`` sampled poses), the turned copies, and
random isotropic rows (the worst case: nearly every candidate within the margin; reported,
not a target), with the candidates kept and the nanoseconds per term of each. It then runs
``python -m ftjam study --poses 10000 --locations A
--json`` in a fresh process and reports its wall time and peak resident memory, and the two
studies at scale of :data:`SCALE_STUDIES` (:func:`scale_studies`): the Gough-Stewart platform
at ``10**5`` poses and location ``base_out``, and the paper's example at ``10**5`` poses and
all its locations, inverse kinematics included.

``python -m ftjam bench --compare --output notebooks/data/study_benchmark.json`` also runs
the method comparison of :mod:`ftjam.methods` at ``c_t = 1, 10, 100, 1000, 10000`` and
stores everything in that file (the study notebook plots it); ``--output
book/data/cost_benchmark.json`` stores the figures that the book's chapter on the cost shows.

Targets (on a 2-core machine; :data:`TARGETS`), and what each bounds:

* the Gough-Stewart study at ``10**5`` poses within 60 s and 2 GB, the example's at ``10**5``
  poses and all locations within 120 s: the wall time of the whole ``python -m ftjam study``
  process (start-up, sampling and inverse kinematics, Jacobians, failure cases, combination,
  output; the pairs spread over one worker process per processor) and its peak resident
  memory (``VmHWM``) plus the sum of its workers' peaks;
* the study at ``10**4`` poses within 20 s and 1 GB (the same measures);
* ``combine`` on ``10**6`` real cases within 60 s: the pruned path's wall time in this
  process, with the cases in memory (:func:`kinds_table`); and within 1 GB, the peak
  resident memory of a fresh process that loads ``10**6`` cases and combines them
  (interpreter and numpy included);
* the Gough-Stewart study at scale spends at most twice as long on its slowest branch as on
  its fastest (each branch's pairs, in the process that ran them);
* the identity path at least 1000x faster than the literal one (the literal time is
  extrapolated from a subsample of entries), the two agreeing to ``1e-9`` relative;
* the pruned path agreeing with the full one to ``1e-12`` (``s_opt`` absolute; ``f_opt``,
  ``log w_opt`` and the largest ``log w`` relative) with the same decisions.

The figures depend on the machine and its load; no test asserts a time. Every time comes with
its processor time (a study's: its process and its workers', over the processors), and the
machine's load average is stored beside them: on a shared machine the wall times grow with the
others' work, and ``targets_met(fig, quiet=True)`` judges the time targets on the processor
times instead, an estimate of the same run on a machine that runs nothing else.
"""

from __future__ import annotations

from ._kinds import (
    kind_cases,
    kinds_table,
)
from ._scaling import (
    combine_scaling,
    scaled_cases,
)
from ._studies import (
    default_location,
    load_average,
    model_study_figures,
    run_study_process,
    scale_studies,
)
from ._targets import (
    COMBINE_TARGET_K,
    FULL_MEASURED_K,
    FULL_SAMPLE_COLUMNS,
    ISOTROPIC_K,
    KINDS_K,
    QUIET_ESTIMATES,
    SCALE_POSES,
    SCALE_STUDIES,
    SCALING_K,
    SET_KINDS,
    TARGETS,
    TILE_DEGREES,
    targets_met,
)
from ._timings import (
    ik_timing,
    run_comparison,
    simulate_timing,
)
from ._weights import (
    identity_log_weights,
    literal_ratios,
    plain_log_weights,
    run_bench,
)

__all__ = [
    "TARGETS",
    "SCALING_K",
    "COMBINE_TARGET_K",
    "FULL_MEASURED_K",
    "FULL_SAMPLE_COLUMNS",
    "TILE_DEGREES",
    "literal_ratios",
    "plain_log_weights",
    "identity_log_weights",
    "run_bench",
    "scaled_cases",
    "combine_scaling",
    "SET_KINDS",
    "KINDS_K",
    "ISOTROPIC_K",
    "kind_cases",
    "kinds_table",
    "ik_timing",
    "simulate_timing",
    "run_study_process",
    "SCALE_POSES",
    "SCALE_STUDIES",
    "scale_studies",
    "default_location",
    "load_average",
    "model_study_figures",
    "run_comparison",
    "QUIET_ESTIMATES",
    "targets_met",
]
