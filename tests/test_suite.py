"""The test suite itself: no property test overrides the hypothesis profiles."""

import re
from pathlib import Path

TESTS = sorted(p for p in Path(__file__).parent.glob("test_*.py") if p.name != "test_suite.py")


def test_no_property_test_fixes_its_own_number_of_examples():
    """A local ``@settings(max_examples=...)`` would override the ``ci`` and ``dev`` profiles,
    so that a longer search (``FTJAM_HYPOTHESIS_PROFILE=dev``) never reached that property;
    slow properties use ``conftest.fewer_examples``, which scales the profile's count."""
    pattern = re.compile(r"settings\([^)]*max_examples\s*=")  # this file is left out
    offenders = [
        f"{path.name}:{n}"
        for path in TESTS
        for n, line in enumerate(path.read_text().splitlines(), start=1)
        if pattern.search(line)
    ]
    assert offenders == []
