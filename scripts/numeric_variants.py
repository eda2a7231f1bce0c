"""Run a command under numeric environments other than this machine's own.

Users' processors differ from the developer's: numpy picks its SIMD code path (``sin``,
``cos``, sums) from the processor, OpenBLAS its kernels (products, inverses, SVDs) and its
number of threads (summation order). A result that changes between these variants would
change on someone's machine, so ``make test-portable`` runs the notebooks, the numeric tests and
``python -m ftjam verify-derivations`` under the first two at once (``no-top-simd+one-thread``).
Usage (from the repository root)::

    .venv/bin/python scripts/numeric_variants.py --list
    .venv/bin/python scripts/numeric_variants.py --only no-top-simd+one-thread -- CMD...

Variants (each applied to the command alone, through its environment):

``no-top-simd``
    numpy without the highest SIMD targets this processor has (AVX-512 where present, else
    AVX2; ``NPY_DISABLE_CPU_FEATURES``): the code path of an older or smaller processor.
``one-thread``
    one BLAS and OpenMP thread (``OPENBLAS_NUM_THREADS=1``, ``OMP_NUM_THREADS=1``).
``blas-avx``
    OpenBLAS forced to its Sandybridge (AVX) kernels (``OPENBLAS_CORETYPE``); offered only where
    that variable is not already set. Run it by hand: a CI machine must not set it.

Variants joined by ``+`` in ``--only`` are one variant whose environment sets all of theirs:
``no-top-simd+one-thread`` runs the command once, with numpy's lower SIMD path and one BLAS
thread at the same time (what ``make test-portable`` runs). Names separated by ``,`` are run one
after the other, or ``--jobs`` at once.

Exit status 0 when the command passed under every variant run, else 1; one summary line per
variant with its duration. With ``--jobs 2`` two variants run at once (their outputs are
printed one after the other when both are done).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

#: numpy's dispatch targets, lowest first, by architecture; the top group present is disabled.
_TARGET_ORDER = ["X86_V3", "X86_V4", "AVX512_ICL", "AVX512_SPR", "ASIMD", "ASIMDHP", "ASIMDDP"]


def top_simd_targets():
    """The highest SIMD dispatch targets of numpy present on this processor (may be empty)."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:  # numpy 1.x
        from numpy.core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    present = [t for t in __cpu_dispatch__ if __cpu_features__.get(t)]
    high = [t for t in _TARGET_ORDER if t in present]
    if "X86_V4" in high:  # disable AVX-512 only: AVX2 (X86_V3) stays, as on a smaller CPU
        high = [t for t in high if t != "X86_V3"]
    return high


def variants(environ=None):
    """The variants this machine can run: ``{name: extra environment}``, in order."""
    environ = os.environ if environ is None else environ
    out = {}
    top = top_simd_targets()
    if top:
        out["no-top-simd"] = {"NPY_DISABLE_CPU_FEATURES": ",".join(top)}
    out["one-thread"] = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    if not environ.get("OPENBLAS_CORETYPE"):
        out["blas-avx"] = {"OPENBLAS_CORETYPE": "Sandybridge"}
    return out


def combined(names, offered):
    """The environment of the variants ``names`` applied together (one variant, ``a+b``).

    Raises ``ValueError`` naming the variants that are not offered, or two variants that set
    one variable to different values.
    """
    unknown = [n for n in names if n not in offered]
    if unknown:
        raise ValueError(f"{unknown} not offered here (offered: {list(offered)})")
    extra = {}
    for name in names:
        for key, value in offered[name].items():
            if extra.get(key, value) != value:
                raise ValueError(f"{'+'.join(names)}: two values for {key}")
            extra[key] = value
    return extra


def _run(name, extra, command):
    env = {**os.environ, **extra}
    t0 = time.perf_counter()
    done = subprocess.run(command, env=env, capture_output=True, text=True, check=False)
    return name, extra, done, time.perf_counter() - t0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--list", action="store_true", help="print the variants offered here")
    parser.add_argument("--only", help="comma-separated variant names to run (default: all)")
    parser.add_argument("--jobs", type=int, default=1, help="variants run at once")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- then the command")
    args = parser.parse_args(argv)
    offered = variants()
    if args.list:
        for name, extra in offered.items():
            print(f"{name}: " + " ".join(f"{k}={v}" for k, v in extra.items()))
        return 0
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("give the command after --")
    names = list(offered) if args.only is None else args.only.split(",")
    chosen = {}
    for name in names:
        try:
            chosen[name] = combined(name.split("+"), offered)
        except ValueError as exc:
            parser.error(f"--only: {exc}")
    if args.jobs < 1:
        parser.error("--jobs must be a positive integer")
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda n: _run(n, chosen[n], command), names))
    status = 0
    for name, extra, done, _ in results:
        setting = " ".join(f"{k}={v}" for k, v in extra.items())
        print(f"=== {name}: {setting} {' '.join(command)}")
        sys.stdout.write(done.stdout)
        sys.stdout.write(done.stderr)
    for name, _, done, seconds in results:
        verdict = "passed" if done.returncode == 0 else f"FAILED (exit {done.returncode})"
        print(f"=== {name}: {verdict} in {seconds:.0f} s")
        status |= done.returncode != 0
    return status


if __name__ == "__main__":
    sys.exit(main())
