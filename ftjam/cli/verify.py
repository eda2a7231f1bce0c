"""``python -m ftjam verify-derivations [--json] [--baseline ...]``: SymPy against the numbers."""

from __future__ import annotations

import sys
from dataclasses import asdict

from .. import verify as _verify
from ..model import LOCATION_A
from ..verify import (
    SEED,
    format_baseline,
    format_table,
    run_baseline,
    run_checks,
)
from ._args import (
    add_count,
    add_json,
    add_output,
    add_seed,
    positive_float,
    print_json,
    write_json,
)
from ._command import Command

__all__ = ["COMMAND", "register", "add_arguments", "run_command", "main"]


def add_arguments(p):
    """Add the options of ``verify-derivations`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``verify-derivations`` sub-parser, or a parser of its own (:func:`main`).
    """
    add_json(p, "print JSON instead of a table")
    p.add_argument(
        "--baseline", action="store_true", help="run the Ref. [4] Lagrange baseline table"
    )
    add_count(p, "--max-poses", "baseline: poses 1..N (default 5)", default=5, metavar=None)
    p.add_argument(
        "--timeout",
        type=positive_float,
        default=60.0,
        help="baseline: seconds per solve (default 60)",
    )
    add_seed(p, "baseline: seed of the poses", default=SEED, metavar=None)
    add_output(p, "--output", "baseline: also write the JSON to this file")


def run_command(args, parser=None):
    """Run ``verify-derivations``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The options of :func:`add_arguments`.
    parser : argparse.ArgumentParser, optional
        Unused (every command's function takes it).

    Returns
    -------
    int
        0 if every check passes, 1 if one fails.
    """
    if args.baseline:
        return _run_baseline_command(args)
    # looked up at run time, so that a caller (a test) may change the lists
    results = run_checks(_verify.CHECKS + _verify.CATALOGUE_CHECKS)
    if args.json:
        print_json([r.to_json() for r in results])
    else:
        print(format_table(results))
    return 0 if all(r.passed for r in results) else 1


def _run_baseline_command(args):
    def progress(row):
        if not args.json:
            print(format_baseline([row]).splitlines()[1], flush=True)

    if not args.json:
        print(format_baseline([]), flush=True)
    rows = run_baseline(args.max_poses, args.timeout, args.seed, progress=progress)
    doc = {
        "command": (
            f"python -m ftjam verify-derivations --baseline --max-poses {args.max_poses} "
            f"--timeout {args.timeout:g} --seed {args.seed}"
            + (f" --output {args.output}" if args.output else "")
        ),
        "method": "SymPy solve_poly_system (lexicographic Groebner basis), exact rationals "
        "(cases rounded to 6 decimals), lambda * t = 1 to exclude F = 0",
        "timeout_seconds": args.timeout,
        "seed": args.seed,
        "branch": 0,
        "location": LOCATION_A.name,
        "rows": [asdict(r) for r in rows],
    }
    if args.output:
        write_json(args.output, doc)
    if args.json:
        return print_json(doc)


#: The ``verify-derivations`` command: its sub-parser (:func:`register`) or a parser of its own
#: (:func:`main`).
COMMAND = Command(
    "verify-derivations",
    run_command,
    help="check every SymPy derivation against the numeric library",
    add_arguments=add_arguments,
    description=(
        "Run every symbolic-vs-numeric check (one line each: name, equation, max abs "
        "error, tolerance, pass/fail); exit 1 if any fails. With --baseline, measure Ref. "
        "[4]'s Lagrange approach against the algebraic method instead."
    ),
)
register, main = COMMAND.register, COMMAND.main

if __name__ == "__main__":
    sys.exit(main())
