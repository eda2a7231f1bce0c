"""Shared test configuration: hypothesis profiles and strategies, the notebooks' environment.

Hypothesis profiles (chosen by the environment variable ``FTJAM_HYPOTHESIS_PROFILE``):

``ci`` (the default)
    60 examples per property, derandomized and without the example database: every run draws
    the same examples, so the test command cannot flake, and a failure is shrunk to a small
    manipulator.
``dev``
    1000 examples per property, a fresh random draw every run, failures remembered in
    ``.hypothesis/``: for a longer local search,
    ``FTJAM_HYPOTHESIS_PROFILE=dev .venv/bin/pytest tests``.
``portable``
    :data:`PORTABLE_EXAMPLES` examples per property, derandomized: the portable check
    (``make test-portable``) runs the numeric tests again under other numeric environments,
    where what matters is that the same computations give the same results, not a new search
    (``ci`` has searched on this machine); ``FTJAM_HYPOTHESIS_PROFILE=dev make test-portable``
    still runs the long search there.

Random manipulators are built from hypothesis strategies of bounded floats (axes and points of
the joints via :mod:`hypothesis.extra.numpy`), never from an integer seed, so that shrinking
moves toward simple axes and points.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import make_exercise_keys
import numpy as np
import pytest
import yaml
from devtools import find_chromium
from hypothesis import HealthCheck, assume, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import ftjam

# The notebooks' kernels: MPLBACKEND is removed by the root conftest.py (loaded by every run).

# -- hypothesis ---------------------------------------------------------------------------------
#: Examples per property of the ``portable`` profile (``make test-portable``).
PORTABLE_EXAMPLES = 20
_COMMON = {
    "deadline": None,
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.filter_too_much],
}
settings.register_profile("ci", max_examples=60, derandomize=True, database=None, **_COMMON)
settings.register_profile("dev", max_examples=1000, derandomize=False, **_COMMON)
settings.register_profile(
    "portable", max_examples=PORTABLE_EXAMPLES, derandomize=True, database=None, **_COMMON
)
PROFILE_VARIABLE = "FTJAM_HYPOTHESIS_PROFILE"
settings.load_profile(os.environ.get(PROFILE_VARIABLE, "ci"))


def fewer_examples(divisor):
    """Settings with ``1 / divisor`` of the loaded profile's examples, for slow properties.

    Scaled from the profile (``ci`` or ``dev``), so that a longer local search reaches the slow
    properties too; never a fixed local count.
    """
    return settings(max_examples=max(3, settings().max_examples // divisor))


#: Largest condition number of a random branch or J_a accepted by the property tests.
MAX_COND = 1e4

#: The golden ratio (the icosahedron's vertices).
PHI = (1.0 + 5.0**0.5) / 2.0


def bounded(low=-1.0, high=1.0):
    """Finite floats in ``[low, high]``."""
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


def arrays(shape, low=-1.0, high=1.0):
    """Float arrays of ``shape`` with every entry drawn from ``bounded(low, high)``."""
    return hnp.arrays(np.float64, shape, elements=bounded(low, high), fill=st.nothing())


def unit_vectors(n=3):
    """Unit vectors of R^n (normalized bounded vectors of norm at least 0.1)."""
    return arrays(n).filter(lambda v: np.linalg.norm(v) >= 0.1).map(lambda v: v / np.linalg.norm(v))


def unit_rows(k, n=3):
    """``k`` unit vectors of R^n as the rows of a (k, n) array."""
    return (
        arrays((k, n))
        .filter(lambda V: np.all(np.linalg.norm(V, axis=1) >= 0.1))
        .map(lambda V: V / np.linalg.norm(V, axis=1, keepdims=True))
    )


def _orthonormal(M):
    q, r = np.linalg.qr(M)
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def _well_conditioned(M):
    with np.errstate(all="ignore"):
        return abs(np.linalg.det(M)) > 0.05


#: Rotation matrices (the orthonormal factor of a well-conditioned bounded 3x3 matrix).
rotations = arrays((3, 3)).filter(_well_conditioned).map(_orthonormal)


@st.composite
def branch_jacobians(draw, kind="revolute", P=None):
    """A well-conditioned branch Jacobian (6, 6).

    ``kind="revolute"``: six revolute joints, unit axes through points of ``[-1, 1]^3``
    (eq. 5, twists about the platform point ``P``, the origin by default);
    ``kind="twist"``: six unit twists (general screws, any pitch).
    """
    if kind == "twist":
        J = draw(unit_rows(6, 6)).T
    else:
        axes, points = draw(unit_rows(6)), draw(arrays((6, 3)))
        J = ftjam.branch_jacobian(axes, points, np.zeros(3) if P is None else P)
    assume(np.linalg.cond(J) < MAX_COND)
    return J


@st.composite
def active_sets(draw, n_branches):
    """Active joints: six in all, spread over the branches (at least one each)."""
    extra = draw(
        st.lists(st.integers(0, n_branches - 1), min_size=6 - n_branches, max_size=6 - n_branches)
    )
    counts = [1 + extra.count(b) for b in range(n_branches)]
    return [sorted(draw(st.permutations(range(6)))[:c]) for c in counts]


@st.composite
def manipulators(draw, n_branches=3, kind="revolute"):
    """A well-conditioned parallel manipulator: ``(branch_jacobians, active)``."""
    Js = [draw(branch_jacobians(kind)) for _ in range(n_branches)]
    active = draw(active_sets(n_branches))
    # J_a^{-1} stacks the active rows of the branch inverses (eq. 6): judge it independently
    inverse = np.vstack([np.linalg.inv(J)[a] for J, a in zip(Js, active, strict=True)])
    assume(np.linalg.cond(inverse) < MAX_COND)
    return Js, active


@st.composite
def failure_cases(draw, K=None, min_K=2, max_K=40):
    """``(B, d)``: ``K`` failure cases, rows ``B`` of norm 0.2 to 2 and ``d`` in [0.2, 2]."""
    K = draw(st.integers(min_K, max_K)) if K is None else K
    B = draw(unit_rows(K)) * draw(arrays((K, 1), 0.2, 2.0))
    d = draw(arrays(K, 0.2, 2.0))
    return B, d


# -- tie-prone failure cases: where floating-point noise could decide ----------------------

#: The mirror y -> -y, the symmetry of the paper's example about the plane of branch 1.
MIRROR_Y = np.diag([1.0, -1.0, 1.0])


def _clear_of_thresholds(V):
    """Every component exactly zero or at least 1e-3 of its row's size: away from the
    tolerance of the sense and tie rules (a component of about ``TOL`` of its vector decides
    the sense by its last bit, a true boundary that no rule can avoid)."""
    A = np.abs(np.atleast_2d(V))
    scale = A.max(axis=1, keepdims=True)
    return bool(np.all((A == 0) | (A >= 1e-3 * scale)))


def clear_unit_rows(k, n=3):
    """:func:`unit_rows` whose components are zero or clearly not (:func:`_clear_of_thresholds`)."""
    return unit_rows(k, n).filter(_clear_of_thresholds)


@st.composite
def tie_prone_cases(draw, max_pairs=6):
    """``(B, d)`` with exact ties: one of four families, drawn by hypothesis.

    ``mirror``: cases and their mirror images (``B M`` with ``M`` the mirror ``y -> -y``, same
    ``d``), so every weight comes in equal pairs; ``equal``: one row in every sense and axis
    permutation, all ratios equal; ``orthogonal``: mutually orthogonal rows (each case's optimum
    useless for the others, as in the paper's example: every weight zero); ``antiparallel``:
    rows and their opposites (the same lines).
    """
    kind = draw(st.sampled_from(["mirror", "equal", "orthogonal", "antiparallel"]))
    if kind == "mirror":
        n = draw(st.integers(1, max_pairs))
        B = draw(clear_unit_rows(n)) * draw(arrays((n, 1), 0.2, 2.0))
        d = draw(arrays(n, 0.2, 2.0))
        return np.vstack([B, B @ MIRROR_Y]), np.concatenate([d, d])
    if kind == "equal":
        v = draw(clear_unit_rows(1))[0]
        rows = {tuple(sgn * v[list(perm)]) for perm in ((0, 1, 2), (1, 2, 0), (2, 0, 1))
                for sgn in (1.0, -1.0)}  # fmt: skip
        B = np.array(sorted(rows))
        return B, np.ones(len(B))
    if kind == "orthogonal":
        Q = draw(rotations.filter(lambda Q: _clear_of_thresholds(Q.T)))
        k = draw(st.integers(2, 3))
        scale = draw(arrays(k, 0.2, 2.0))
        return Q[:, :k].T * scale[:, None], draw(arrays(k, 0.2, 2.0))
    n = draw(st.integers(1, max_pairs))
    B = draw(clear_unit_rows(n)) * draw(arrays((n, 1), 0.2, 2.0))
    d = draw(arrays(n, 0.2, 2.0))
    return np.vstack([B, -B]), np.concatenate([d, d])


@st.composite
def cancelling_cases(draw, max_extra=3):
    """``(B, d)`` where the paper's senses cancel: one of two families, drawn by hypothesis.

    ``antiparallel_orthogonal``: a row ``a`` and a row along ``-a`` (the same line, opposite
    given senses) with rows orthogonal to ``a``: every weight is zero, the senses stay as
    given and ``a`` cancels in eq. (18), so the paper's ``s_opt`` restores neither case of
    ``a``'s line. ``mirror_antiparallel``: rows and the mirror images ``y -> -y`` of their
    opposites, so that mirror twins enter with opposite given senses.
    """
    kind = draw(st.sampled_from(["antiparallel_orthogonal", "mirror_antiparallel"]))
    if kind == "antiparallel_orthogonal":
        Q = draw(rotations.filter(lambda Q: _clear_of_thresholds(Q.T)))
        n = draw(st.integers(1, max_extra))
        others = Q[:, 1:3] @ draw(unit_rows(n, 2)).T  # columns: unit vectors orthogonal to a
        rows = np.vstack([Q[:, 0], -Q[:, 0], others.T])
        scale = draw(arrays(len(rows), 0.2, 2.0))
        return rows * scale[:, None], draw(arrays(len(rows), 0.2, 2.0))
    n = draw(st.integers(1, max_extra))
    B = draw(clear_unit_rows(n)) * draw(arrays((n, 1), 0.2, 2.0))
    d = draw(arrays(n, 0.2, 2.0))
    return np.vstack([B, -B @ MIRROR_Y]), np.concatenate([d, d])


def mirror_pose(pose):
    """The mirror image ``y -> -y`` of a pose of the example (branch 1 maps to itself)."""
    tx, ty, tz, px, py, pz = pose
    return np.array([-tx, ty, -tz, px, -py, pz])


_EXAMPLE_MODEL = []


def _example_model():
    """The example manipulator, built once."""
    if not _EXAMPLE_MODEL:
        _EXAMPLE_MODEL.append(ftjam.model.example_manipulator())
    return _EXAMPLE_MODEL[0]


@st.composite
def example_mirror_cases(draw):
    """``(B, d)`` of branch 1 of the example at location A, at two poses near the example pose.

    ``pair``: a pose within 2 degrees and 1 cm of the example pose and its mirror image;
    ``symmetric``: two poses that are their own mirror images (offsets in ``theta_y``,
    ``p_x``, ``p_z`` only), so that each pose's two cases are orthogonal and every weight is
    zero, as at the example pose; ``theta_x``: the poses ``theta_x = +-t``.
    """
    from ftjam.model import EXAMPLE_POSE
    from ftjam.study import failure_cases

    kind = draw(st.sampled_from(["pair", "symmetric", "theta_x"]))
    pose0 = np.asarray(EXAMPLE_POSE, dtype=float)
    if kind == "pair":
        pose = pose0 + draw(arrays(6)) * [2.0, 2.0, 2.0, 0.01, 0.01, 0.01]
        poses = np.array([pose, mirror_pose(pose)])
    elif kind == "symmetric":
        offsets = draw(arrays((2, 3))) * [2.0, 0.01, 0.01]
        poses = np.tile(pose0, (2, 1))
        poses[:, [1, 3, 5]] += offsets
    else:
        t = draw(bounded(-2.0, 2.0))
        poses = np.tile(pose0, (2, 1))
        poses[:, 0] += [t, -t]
    model = _example_model()
    assume(model.reachable(poses).all())
    cases = failure_cases(model, poses, 0)
    return cases.B, cases.d


def perturbed(x, noise, relative=1e-12):
    """``x`` plus noise of ``relative`` times its largest magnitude (zeros move too)."""
    x = np.asarray(x, dtype=float)
    return x + relative * float(np.abs(x).max()) * np.asarray(noise, dtype=float)


def spread(K, n=3, offset=0.0):
    """``K`` deterministic, evenly spread points of ``[-1, 1]^n`` (a Kronecker sequence)."""
    steps = np.array([5**0.5 - 1, 2**0.5, 3**0.5, 7**0.5, 11**0.5])[:n] / 2
    return 2.0 * ((np.arange(1, K + 1)[:, None] * steps + offset) % 1.0) - 1.0


@st.composite
def clustered_cases(draw, min_clusters=1, max_clusters=4, min_size=1, max_size=60):
    """``(B, d)`` in a few clusters of directions, as a branch's cases over many poses are.

    Each cluster has a unit centre, a width in [0.001, 0.3] and ``min_size`` to ``max_size``
    rows: the centre plus the width times the points of :func:`spread` turned by a drawn
    rotation, scaled by 0.2 to 2; ``d`` in [0.2, 2]. Only these few numbers are drawn (the
    sets can be large), so a failure shrinks to fewer, smaller, simpler clusters. Sets like
    these are where the pruned combination prunes.
    """
    n = draw(st.integers(min_clusters, max_clusters))
    centres = draw(unit_rows(n))
    sizes = draw(st.lists(st.integers(min_size, max_size), min_size=n, max_size=n))
    widths = draw(arrays(n, 1e-3, 0.3))
    K = sum(sizes)
    turns = np.concatenate([np.repeat(draw(rotations)[None], k, axis=0) for k in sizes])
    noise = np.einsum("kij,kj->ki", turns, spread(K, offset=draw(bounded(0.0, 1.0))))
    B = np.repeat(centres, sizes, axis=0) + np.repeat(widths, sizes)[:, None] * noise
    assume(np.all(np.linalg.norm(B, axis=1) >= 0.1))
    scale, d = (0.2 + 0.9 * (1.0 + spread(K, 2, draw(bounded(0.0, 1.0))))).T
    return B * scale[:, None], d


#: Axes of the regular polyhedra, unnormalized: every pair meets at the same angle, so every
#: candidate of a set built from one of them has the same weight (eq. 16) up to rounding.
SYMMETRIC_AXES = {
    "cube diagonals": [[1, 1, 1], [1, 1, -1], [1, -1, 1], [-1, 1, 1]],
    "icosahedron vertices": [
        [0, 1, PHI],
        [0, 1, -PHI],
        [1, PHI, 0],
        [1, -PHI, 0],
        [PHI, 0, 1],
        [PHI, 0, -1],
    ],
}


@st.composite
def prune_tie_cases(draw):
    """``(B, d)`` on which a sense or a singular value may tie, or the pruned path cannot prune.

    One of: a symmetric set (the axes of :data:`SYMMETRIC_AXES`, rotated, each repeated, one
    scale and ``d`` for all: every weight equal); one direction repeated; random rows and their
    mirror images in a random plane; random rows with antiparallel copies and, for some, an
    exactly perpendicular partner (zero ratios); pairs of perpendicular rows (every weight
    zero); one case.
    """
    kind = draw(
        st.sampled_from(["symmetric", "repeated", "mirror", "orthogonal", "zero", "single"])
    )
    if kind == "symmetric":
        axes = np.array(SYMMETRIC_AXES[draw(st.sampled_from(sorted(SYMMETRIC_AXES)))], float)
        axes = axes / np.linalg.norm(axes, axis=1, keepdims=True)
        B = np.tile(axes @ draw(rotations).T, (draw(st.integers(1, 5)), 1))
        return B * draw(bounded(0.2, 2.0)), np.full(B.shape[0], draw(bounded(0.2, 2.0)))
    if kind == "repeated":
        K = draw(st.integers(1, 40))
        B = draw(unit_vectors()) * draw(arrays((K, 1), 0.2, 2.0))
        return B, draw(arrays(K, 0.2, 2.0))
    if kind == "single":
        return draw(failure_cases(K=1))
    B, d = draw(failure_cases(min_K=1, max_K=20))
    if kind == "mirror":
        n = draw(unit_vectors())
        return np.vstack([B, B - 2.0 * np.outer(B @ n, n)]), np.concatenate([d, d])
    if kind == "orthogonal":
        h = draw(st.integers(1, B.shape[0]))  # rows with a perpendicular partner
        partners = np.cross(B[:h], draw(unit_rows(h)))
        assume(np.all(np.linalg.norm(partners, axis=1) >= 0.1))
        return np.vstack([B, -0.5 * B, partners]), np.concatenate([d, d, d[:h]])
    partners = np.cross(B, draw(unit_rows(B.shape[0])))  # kind == "zero"
    assume(np.all(np.linalg.norm(partners, axis=1) >= 0.1))
    return np.vstack([B, partners]), np.concatenate([d, d])


branch_counts = st.sampled_from([2, 3, 6])
branch_kinds = st.sampled_from(["revolute", "twist"])


def random_unit(rng, n=3):
    """A uniformly random unit vector of R^n (for the tests that are not properties)."""
    v = rng.normal(size=n)
    return v / np.linalg.norm(v)


def random_branch(rng, P=None):
    """A random revolute branch Jacobian (6, 6) from a seeded generator (non-property tests)."""
    P = np.zeros(3) if P is None else np.asarray(P, float)
    axes = np.array([random_unit(rng) for _ in range(6)])
    points = rng.uniform(-1.0, 1.0, size=(6, 3))
    return ftjam.branch_jacobian(axes, points, P)


ROOT = Path(__file__).resolve().parents[1]


def toc_documents():
    """The documents of ``_toc.yml`` in reading order (root first, sections after their
    chapter), as paths without suffix."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    docs = [toc["root"]]

    def walk(entries):
        for entry in entries:
            docs.append(entry["file"])
            walk(entry.get("sections", []))

    for part in toc.get("parts", []):
        walk(part["chapters"])
    return docs


#: The matplotlib backend in the environment of the session's book build (not the inline one).
BOOK_BUILD_MPLBACKEND = "Agg"

#: Frames of each animation of the session's book build (``FTJAM_BOOK_FRAMES``, read by the
#: chapter book/after_the_jam.md; ``make book`` draws its own default): enough for the tests of
#: the animations (at least 10 frames, every control stepped), a third of the book's cost.
BOOK_BUILD_FRAMES = 12


#: The folder of the session's book build (under its output root) where its kernels record the
#: exercises' answers (``scripts/make_exercise_keys.py``, :func:`recording_environment`).
BOOK_ANSWER_LOG = "answers"

#: The PDF of the session's book build, being printed in the background: {output root: future}.
_BOOK_PDFS = {}


def _print_book_pdf(out, chromium):
    """``make pdf`` on the session's book build: its single page (reusing the build's
    executions), printed by headless Chromium; the PDF's path."""
    import build_pdf

    page = build_pdf.build_singlehtml(out)
    return build_pdf.print_pdf(page, out / "pdf" / "ftjam-book.pdf", chromium=chromium)


def build_failure(result, tail=4000):
    """What a failed book build says: every warning and error line, then the log's tail.

    The warning that failed a ``-W`` build is printed when the page is read, long before the
    end of the log; the tail alone would not show it.
    """
    log = result.stdout + result.stderr
    flagged = [line for line in log.splitlines() if "WARNING" in line or "ERROR" in line]
    flagged = [line for line in flagged if "Kernel is running over TCP" not in line]
    return "\n".join(["warnings and errors:", *flagged, "", "the log's tail:", log[-tail:]])


@pytest.fixture(scope="session")
def book_build(tmp_path_factory, request):
    """Build the book once per test session with the README's command; return the output root.

    The HTML is in ``<root>/_build/html``; a later build with another builder and the same
    ``--path-output`` (the PDF's single page) reuses its environment. When a test of the
    session needs the PDF (:func:`book_pdf`) and Chromium is there, the PDF is started in the
    background as soon as the HTML is built, so that it is printed while the other tests of the
    book (the browser check of every page) run.
    """
    missing = [
        doc
        for doc in toc_documents()
        if not any((ROOT / (doc + suffix)).exists() for suffix in (".md", ".ipynb"))
    ]
    if missing:
        pytest.fail(f"_toc.yml names documents that do not exist: {missing}")
    out = tmp_path_factory.mktemp("book")
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(jupyter_book), "build", str(ROOT), "--path-output", str(out)]
    cmd += ["-W", "-n", "--keep-going"]
    # with a non-inline backend in the environment, as many CI images and dotfiles set it: the
    # book must not depend on it (its extension removes it before the kernels start)
    env = {**os.environ, "MPLBACKEND": BOOK_BUILD_MPLBACKEND}
    env["FTJAM_BOOK_FRAMES"] = str(BOOK_BUILD_FRAMES)
    # every kernel records its cells and the solutions' answers (the exercises' keys are checked
    # against the answers of the very executions the book shows, not of a second run)
    env.update(make_exercise_keys.recording_environment(out / BOOK_ANSWER_LOG))
    result = subprocess.run(
        cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=900, check=False
    )
    if result.returncode != 0:
        pytest.fail(f"the book build failed (exit {result.returncode}):\n{build_failure(result)}")
    chromium = find_chromium()
    wanted = any("book_pdf" in getattr(item, "fixturenames", ()) for item in request.session.items)
    if wanted and chromium is not None:
        pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="book-pdf")
        _BOOK_PDFS[out] = pool.submit(_print_book_pdf, out, chromium)
        pool.shutdown(wait=False)
    return out


@pytest.fixture(scope="session")
def book_pdf(book_build, chromium):
    """The PDF of the session's book build (``scripts/build_pdf.py``), started by
    :func:`book_build` in the background when it could be, else printed now."""
    future = _BOOK_PDFS.get(book_build)
    return future.result() if future is not None else _print_book_pdf(book_build, chromium)


_PDF_TEXTS = {}


def pdf_page_texts(pdf):
    """The text of every page of a PDF, each run of white space one space (read once per file).

    By poppler's ``pdftotext`` when it is installed (``make test`` installs it with Chromium;
    about ten times faster on the book's PDF, and it reads the math's glyphs too), else by
    pypdf.
    """
    pdf = Path(pdf)
    if pdf not in _PDF_TEXTS:
        exe = shutil.which("pdftotext")
        if exe is not None:
            out = subprocess.run(
                [exe, "-enc", "UTF-8", str(pdf), "-"], capture_output=True, text=True, check=True
            ).stdout
            pages = out.split("\f")[:-1]  # each page ends with a form feed
        else:
            from pypdf import PdfReader

            pages = [page.extract_text() or "" for page in PdfReader(pdf).pages]
        _PDF_TEXTS[pdf] = tuple(re.sub(r"\s+", " ", text).strip() for text in pages)
    return _PDF_TEXTS[pdf]


@pytest.fixture(scope="session")
def built_book(book_build):
    """The HTML directory of the session's book build."""
    return book_build / "_build" / "html"


#: Why the browser tests skip when no Chromium is found (shown by ``pytest -ra``).
CHROMIUM_MISSING = (
    "Chromium not found: the browser tests (built book, PDF, JupyterLab) need it "
    "(Debian: apt-get install chromium; `make test` installs it when run as root with apt-get)"
)


def chromium_or_skip():
    """The Chromium executable, or a skip of the calling test with :data:`CHROMIUM_MISSING`.

    The browser tests run whenever Chromium is found, whatever the environment (``CI`` set or
    not); they skip only when it is absent, and say so.
    """
    path = find_chromium()
    if path is None:
        pytest.skip(CHROMIUM_MISSING)
    return path


@pytest.fixture(scope="session")
def chromium():
    """Headless Chromium for the browser tests (the built book, its PDF, JupyterLab)."""
    return chromium_or_skip()


@pytest.fixture
def rng():
    """A seeded generator for tests that need a few random numbers."""
    return np.random.default_rng(12345)


# -- the book's tests ---------------------------------------------------------------------------

#: The marker of every test that needs the session's book build (given by the fixtures it uses).
BOOK_MARKER = "book"
BOOK_FIXTURES = frozenset({"book_build", "built_book"})


def pytest_collection_modifyitems(config, items):
    """Mark ``book`` every test that uses the session's book build, whatever its file, so that
    ``make test`` can run them (``pytest -m book``) beside the rest (``-m "not book"``)."""
    for item in items:
        if BOOK_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(BOOK_MARKER)
