"""The built book says only what is true: one check for each kind of error its readers found.

Each test reads the HTML of the session's book build (the ``built_book`` fixture of
conftest.py) or the sources, and fails on the kind of statement a student found untrue or
confusing: a figure without caption, alt text or width; a heading numbered twice; a list marker
inside a sentence; a citation label shared by two works or a reference number of the paper
quoted as if it were the book's; equation numbers beyond (20) not said to be the book's own; a
printed axis outside the one sense rule; a number of a caption or an alt text that is not the
data's.
"""

from __future__ import annotations

import functools
import json
import re
import struct
from pathlib import Path

import numpy as np
import pytest
from bs4 import BeautifulSoup

import ftjam
from conftest import toc_documents
from ftjam.checks import canonical_axis

ROOT = Path(__file__).resolve().parents[1]

#: Narrowest figure the pages show (pixels of the PNG).
MIN_FIGURE_WIDTH = 900

#: Fewest words of a real alt text.
MIN_ALT_WORDS = 5

#: Chapters whose figures are held to the figure rule by their own open fixes today (narrow maps,
#: animations drawn by JavaScript without alt text); remove a name when its chapter is fixed.
FIGURES_FIXED_ELSEWHERE = frozenset(
    {"book/where_and_what_kind", "notebooks/own_manipulator", "book/after_the_jam"}
)


@functools.cache
def _parsed(path):
    return BeautifulSoup(path.read_text(), "html.parser")


def _soup(built_book, doc):
    """The parsed page of ``doc``, parsed once per session (read only: copy it to change it)."""
    return _parsed(built_book / f"{doc}.html")


#: What :func:`_prose` leaves out: code, code outputs and math.
PROSE_SKIP = "pre, div.cell_output, div.cell_input, code, span.math, div.math"


def _text_without(element, skip):
    """``element.get_text(" ", strip=True)`` without the strings inside the nodes that the CSS
    selector ``skip`` selects (the element itself is never left out), and without copying it."""
    left_out = {id(node) for node in element.select(skip)}
    parts = []
    for string in element.strings:
        node, inside = string.parent, False
        while node is not None and node is not element:
            if id(node) in left_out:
                inside = True
                break
            node = node.parent
        if not inside and string.strip():
            parts.append(string.strip())
    return " ".join(parts)


def _article(built_book, doc):
    article = _soup(built_book, doc).select_one("article")
    assert article is not None, doc
    return article


def _png_width(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">I", head[16:20])[0]


def _prose(element):
    """The text of ``element`` without code, code outputs and math."""
    return _text_without(element, PROSE_SKIP).replace("\u2019", "'")  # smart quotes


# -- figures ---------------------------------------------------------------------------------


def test_every_figure_has_a_caption_real_alt_text_and_at_least_900_px(built_book):
    problems = []
    for doc in toc_documents():
        if doc in FIGURES_FIXED_ELSEWHERE:
            continue
        page = built_book / f"{doc}.html"
        for img in _article(built_book, doc).find_all("img"):
            src, alt = img.get("src", ""), " ".join(img.get("alt", "").split())
            where = f"{doc}: {src or img}"
            if not src:
                problems.append(f"{where}: an image without a file")
                continue
            figure = img.find_parent("figure")
            caption = figure.find("figcaption") if figure is not None else None
            if caption is None or not caption.get_text(strip=True):
                problems.append(f"{where}: no caption")
            name = Path(src).name
            if len(alt.split()) < MIN_ALT_WORDS or name in alt or alt.startswith(".."):
                problems.append(f"{where}: no real alt text ({alt[:40]!r})")
            path = (page.parent / src).resolve()
            if path.suffix == ".png" and _png_width(path) < MIN_FIGURE_WIDTH:
                problems.append(f"{where}: {_png_width(path)} px wide")
    assert not problems, "\n".join(problems)


# -- headings and lists ----------------------------------------------------------------------

#: A heading text that carries a numbering of its own after the book's section number.
_OWN_NUMBER = re.compile(r"^(\(?\d+[.):]|\(?[ivxIVX]+[.)]\s|step\s+\d+|part\s+\d+)", re.IGNORECASE)


def test_no_heading_is_numbered_twice(built_book):
    problems = []
    for doc in toc_documents():
        for h in _article(built_book, doc).find_all(["h1", "h2", "h3", "h4", "h5", "h6"]):
            number = h.find("span", class_="section-number")
            text = h.get_text("", strip=True).removesuffix("#").strip()
            if number is not None:
                text = text.removeprefix(number.get_text().strip()).strip()
            if number is not None and _OWN_NUMBER.match(text):
                problems.append(f"{doc}: {h.get_text(' ', strip=True)}")
    assert not problems, "\n".join(problems)


def _markdown_sources():
    """``(path, text)`` of every MyST chapter and every markdown cell of the notebooks."""
    for path in sorted((ROOT / "book").rglob("*.md")):
        yield path, path.read_text()
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            if cell["cell_type"] == "markdown":
                yield path, "".join(cell["source"])


_LIST_START = re.compile(r"\s*(\d+[.)]|[-*+])\s")


def test_no_numbered_list_starts_inside_a_paragraph_of_the_sources():
    """A line of a wrapped sentence that begins with "1." starts a list in the middle of the
    sentence (CommonMark lets such a list interrupt a paragraph): the number is lost and the rest
    of the sentence becomes an item. A list must follow a blank line."""
    problems = []
    for path, text in _markdown_sources():
        fence = False
        lines = text.splitlines()
        for i, line in enumerate(lines):
            if line.strip().startswith(("```", "~~~")):
                fence = not fence
            if fence or i == 0 or not re.match(r"\s*1[.)]\s", line):
                continue
            prev = lines[i - 1].strip()
            if prev and not _LIST_START.match(prev) and not prev.startswith((":::", "|", "#", "<")):
                problems.append(f"{path.relative_to(ROOT)}: {prev[-50:]!r} / {line[:40]!r}")
    assert not problems, "\n".join(problems)


def test_no_list_marker_inside_a_sentence_of_the_built_pages(built_book):
    """A list whose first item starts a new sentence (a capital) right after a paragraph that
    ends without terminal punctuation is a sentence cut by a list marker."""
    problems = []
    for doc in toc_documents():
        if doc.startswith("book/api/"):
            continue  # field lists of the docstrings
        for lst in _article(built_book, doc).find_all(["ol", "ul"]):
            prev = lst.find_previous_sibling()
            if prev is None or prev.name != "p" or "admonition-title" in prev.get("class", []):
                continue
            before, first = prev.get_text(" ", strip=True), lst.get_text(" ", strip=True)
            if before and first[:1].isupper() and not re.search(r"[.:;!?][)\"”’]*$", before):
                problems.append(f"{doc}: {before[-50:]!r} / {first[:40]!r}")
    assert not problems, "\n".join(problems)


# -- citations -------------------------------------------------------------------------------


def test_every_citation_label_names_one_bibliography_entry(built_book):
    """One author-year label, one entry, both ways; every link lands on an entry."""
    entries = {
        div["id"]: div.get_text(" ", strip=True)
        for div in _article(built_book, "book/bibliography").select("div.citation")
    }
    assert entries
    targets, labels = {}, {}
    for doc in toc_documents():
        for span in _article(built_book, doc).select("span.bibtex-citation, span.citation"):
            links = span.find_all("a", href=True)
            for a in links:
                target = a["href"].split("#")[-1]
                # one citation: "Roberts and Maciejewski [1996]" (textual, the year linked) and
                # "[Roberts and Maciejewski, 1996]" (in brackets) are the same label
                text = span.get_text(" ", strip=True) if len(links) == 1 else a.get_text(" ")
                label = " ".join(re.sub(r"[\[\],]", " ", text).split())
                assert target in entries, f"{doc}: {label} links to no entry"
                targets.setdefault(label, set()).add(target)
                labels.setdefault(target, set()).add(label)
    assert targets
    shared = {label: t for label, t in targets.items() if len(t) > 1}
    assert not shared, f"labels naming several works: {shared}"
    several = {t: lab for t, lab in labels.items() if len(lab) > 1}
    assert not several, f"works cited under several labels: {several}"


def test_no_two_bibliography_entries_share_an_author_year_label():
    from pybtex.database import parse_file

    seen = {}
    for key, entry in parse_file(ROOT / "book" / "references.bib").entries.items():
        people = entry.persons.get("author", [])
        names = [" ".join(p.last_names) for p in people]
        label = (names[0] + " et al." if len(names) > 2 else " and ".join(names)) + ", "
        label += entry.fields.get("year", "n.d.")
        assert label not in seen, f"{key} and {seen[label]} both render {label!r}"
        seen[label] = key


#: A reference number in brackets: the paper's, unless the text says so.
_REF_NUMBER = re.compile(r"\bRefs?\.\s*\[\d+\]")


def test_the_papers_reference_numbers_are_quoted_as_the_papers(built_book):
    """The book's bibliography numbers its own list; "Ref. [4]" in a chapter must say it is the
    paper's number. The API pages quote the docstrings, whose numbers the API index explains."""
    problems = []
    api_quotes = False
    for doc in toc_documents():
        text = _prose(_article(built_book, doc))
        for m in _REF_NUMBER.finditer(text):
            if doc.startswith("book/api/"):
                api_quotes = True
                continue
            around = text[max(0, m.start() - 12) : m.end() + 14]
            if "paper's Ref" not in around and "of the paper" not in around:
                problems.append(f"{doc}: {around!r}")
    assert not problems, "\n".join(problems)
    if api_quotes:
        index = _prose(_article(built_book, "book/api/index"))
        assert "the paper's reference numbers" in index


# -- equation numbers ------------------------------------------------------------------------


def test_equation_numbers_beyond_20_are_stated_as_the_books_own(built_book):
    numbers = set()
    for doc in toc_documents():
        for span in _article(built_book, doc).select("span.eqno"):
            m = re.match(r"\((\d+)\)", span.get_text(strip=True))
            if m:
                numbers.add(int(m.group(1)))
    assert set(range(1, 21)) <= numbers
    assert max(numbers) > 20  # the chapter after the jam numbers its own
    problems = []
    for doc in toc_documents():
        for p in _article(built_book, doc).find_all("p"):
            text = " ".join(_prose(p).split())
            claims = re.search(r"(equation numbers|keep the paper's numbers|Equations keep)", text)
            if claims and "paper" in text and not ("beyond (20)" in text and "own" in text):
                problems.append(f"{doc}: {text[:120]!r}")
    assert not problems, "\n".join(problems)
    intro = " ".join(_prose(_article(built_book, "book/intro")).split())
    assert "beyond (20)" in intro and "book's own" in intro


# -- the sense rule ----------------------------------------------------------------------------

_NUM = r"[-+]?\d+(?:\.\d*)?(?:e[-+]?\d+)?"
_VEC = _NUM + r"(?:\s*,?\s+|\s*,\s*)" + _NUM + r"(?:\s*,?\s+|\s*,\s*)" + _NUM
_LABELLED = re.compile(
    r"(?P<label>[A-Za-z][\w'\- ()/|]*?)\s*(?:=|:|computed)?\s*\[\s*(?P<v>" + _VEC + r")\s*\]"
)
#: Labels of returned axes (optimal, combined, max-min, mirror, any "axis" or "direction").
_AXIS_LABEL = re.compile(
    r"(^|[\s(])(a_?\d+|a_opt|a_r|s_?\d+|s_opt|s_k|axis|direction|resultant|twin)$", re.IGNORECASE
)
#: Prose before a glued 3-vector that makes it an axis.
_AXIS_WORDS = re.compile(r"axis|axes|twin|mirror|\\mathbf\{?[as]\b|\\mathbf\{[as]\}|s_\{opt\}")


def _vector(text):
    return np.array([float(x) for x in re.split(r"[\s,]+", text.strip())])


def _is_canonical(v):
    """Whether the printed vector is in the sense of :func:`ftjam.checks.canonical_axis`."""
    return float(canonical_axis(v) @ v) > 0.0


def test_every_printed_axis_goes_through_the_one_sense_rule(built_book):
    """Code outputs and glued values: an axis printed alone is in the canonical sense of
    ftjam.checks.canonical_axis (first non-negligible component positive). A joint's axis
    printed with its point or in a description is the joint's geometry (its sense is its
    positive rotation) and the paper's printed values are quoted in the paper's senses; they are
    left out."""
    problems, checked = [], 0
    for doc in toc_documents():
        article = _article(built_book, doc)
        for out in article.select("div.cell_output pre, div.output pre"):
            for line in out.get_text().splitlines():
                if any(word in line for word in ("point", "type =", "published")):
                    continue  # a joint's geometry, a description's joint, the paper's value
                for m in _LABELLED.finditer(line):
                    label, v = m.group("label").strip(), _vector(m.group("v"))
                    if v.size != 3 or not _AXIS_LABEL.search(label) or not v.any():
                        continue
                    checked += 1
                    if not _is_canonical(v):
                        problems.append(f"{doc}: {line.strip()[:90]}")
        for span in article.select("span.pasted-text"):
            m = re.fullmatch(r"\s*[\[(]\s*(" + _VEC + r")\s*[\])]\s*", span.get_text())
            if not m:
                continue
            before = ""
            for node in span.previous_elements:
                if isinstance(node, str):
                    before = node + before
                    if len(before) > 80:
                        break
            if _AXIS_WORDS.search(before[-80:]):
                checked += 1
                if not _is_canonical(_vector(m.group(1))):
                    problems.append(f"{doc}: ...{before[-50:]!r} {span.get_text()}")
    assert checked > 20  # the pattern still finds the book's axes
    assert not problems, "\n".join(problems)


# -- numbers of captions and alt texts against their data -----------------------------------


def _figure(built_book, doc, name):
    """The caption and the alt text of the figure labelled ``name`` on page ``doc``."""
    anchor = _article(built_book, doc).find(id=name)
    assert anchor is not None, f"{doc} has no {name}"
    figure = anchor if anchor.name == "figure" else anchor.find_parent("figure")
    caption = " ".join(figure.find("figcaption").get_text(" ", strip=True).split())
    return caption, " ".join(figure.find("img")["alt"].split())


def test_chapter_one_figures_give_the_models_dimensions(built_book):
    from ftjam.model import EXAMPLE_POSE

    model = ftjam.example_manipulator()
    g = model.geometry
    caption, _ = _figure(built_book, "book/jam", "fig-manipulator")
    height = float(re.search(r"P at height (\d\.\d+) m", caption).group(1))
    assert height == pytest.approx(EXAMPLE_POSE[5], abs=5e-4)
    _, alt = _figure(built_book, "book/jam", "fig-branch-dimensions")
    value = {k: float(v) for k, v in re.findall(r"\b(b|L0|L1|e) = (\d\.\d+)", alt)}
    assert value == pytest.approx({"b": g.b, "L0": g.L0, "L1": g.L1, "e": g.e}, abs=5e-4)
    assert float(re.search(r"forearm, (\d\.\d+) long", alt).group(1)) == pytest.approx(
        g.forearm, abs=5e-4
    )
    assert float(re.search(r"height (\d\.\d+)", alt).group(1)) == pytest.approx(
        EXAMPLE_POSE[5], abs=5e-4
    )
    chain = model.chains(np.asarray(EXAMPLE_POSE))
    above_mm = 1e3 * (chain.centre[0] - chain.P[0]) @ chain.R[0][:, 2]
    assert float(re.search(r"S, (\d+) mm above the platform corner", alt).group(1)) == round(
        above_mm
    )
    _, points = model.joint_axes_points(EXAMPLE_POSE)
    x, z = (float(v) for v in re.search(r"near x = (-?\d\.\d+), z = (\d\.\d+)", alt).groups())
    assert (x, z) == pytest.approx((points[0, 1, 0], points[0, 1, 2]), abs=5e-3)
    assert float(re.search(r"B1 at x = (-?\d\.\d+)", alt).group(1)) == pytest.approx(
        points[0, 0, 0], abs=5e-2
    )


def _quadrant(axis):
    from ftjam.plotting import fold_to_upper, lambert_project

    x, y = lambert_project(fold_to_upper(axis)[0])[0]
    return ("upper" if y > 0 else "lower") + "-" + ("left" if x < 0 else "right")


def test_example_hemisphere_map_places_each_marker_where_the_data_is(built_book):
    """Fig. fig-example-f1f3: star (s_opt), grey cross (mirror) and green square (max-min axis)
    with the legend of ftjam.plotting.hemisphere.OTHER_MARKERS, in the lobes the data gives."""
    import ftjam.reproduction as rep
    from ftjam.methods import max_min_method
    from ftjam.model import ACTIVE, EXAMPLE_POSE, LOCATION_A
    from ftjam.plotting import fold_to_upper, lambert_project
    from ftjam.plotting.hemisphere import OTHER_MARKERS

    model = ftjam.example_manipulator()
    J = model.branch_jacobians(EXAMPLE_POSE)[0]
    p_r = LOCATION_A.p_r(model, EXAMPLE_POSE)
    cases = [ftjam.failure_case(J, j, p_r) for j in ACTIVE[0]]
    B, d = np.array([c[0] for c in cases]), np.array([c[1] for c in cases])
    result = ftjam.combine(B, d)
    mirror, _ = rep.mirror_axis(result)
    maxmin = max_min_method(B, d).axis
    caption, alt = _figure(built_book, "notebooks/example", "fig-example-f1f3")
    assert OTHER_MARKERS["mirror axis"][0] == "X" and OTHER_MARKERS["max-min axis"][0] == "s"
    assert "mirror (grey cross)" in caption and "max-min axis (green square)" in caption
    star = re.search(r"red star sits in the (\w+-\w+) lobe", alt)
    pair = re.search(r"grey cross and, just below it, a green square sit in the (\w+-\w+)", alt)
    assert star and pair, alt
    assert star.group(1) == _quadrant(result.s_opt)
    assert pair.group(1) == _quadrant(mirror) == _quadrant(maxmin)
    height = {
        k: lambert_project(fold_to_upper(v)[0])[0, 1] for k, v in (("m", maxmin), ("x", mirror))
    }
    assert height["m"] < height["x"]  # "just below"


def test_interactive_default_view_alt_text_gives_the_computed_ratio(built_book):
    from ftjam.interactive import interactive_state

    state = interactive_state()
    caption, alt = _figure(built_book, "notebooks/interactive", "fig-interactive-default")
    assert float(re.search(r"f = (\d\.\d+)", alt).group(1)) == pytest.approx(state.f, abs=5e-4)
    assert "default values" in caption


def test_fragility_exercise_figure_alt_text_gives_the_sweeps_values(built_book):
    """The figure of the exercise on moving along y: the values its alt text reads off the
    charts are the sweep's (the y component of s_opt, the two ratios, the max-min level)."""
    from ftjam.plotting.fragility import fragility_sweep

    sweep = fragility_sweep([-0.004, -0.002, 0.002, 0.004], "p_y")
    _, alt = _figure(built_book, "book/many_cases", "fig-fragility-py")
    neg, pos = (
        float(v)
        for v in re.search(
            r"about ([-+]\d\.\d) for the two negative offsets and about ([-+]\d\.\d)", alt
        ).groups()
    )
    np.testing.assert_allclose(sweep.library_s[:2, 1], neg, atol=0.05)
    np.testing.assert_allclose(sweep.library_s[2:, 1], pos, atol=0.05)
    low, high = (
        float(v) for v in re.search(r"flat lines near (\d\.\d) and (\d\.\d)", alt).groups()
    )
    np.testing.assert_allclose(np.sort(sweep.library_f, axis=1), [[low, high]] * 4, atol=0.05)
    assert "just above zero" in alt and np.all(
        (sweep.pair_library_min_f > 0) & (sweep.pair_library_min_f < 0.05)
    )
    assert "just above 1" in alt and np.all(
        (sweep.pair_max_min_f > 1) & (sweep.pair_max_min_f < 1.05)
    )


# -- markers named by alt texts against the markers the plots draw ---------------------------

#: Words of an alt text that name a kind of mark, and the marks that fit them.
_MARK_WORDS = {
    "cross": "cross",
    "crosses": "cross",
    "square": "square",
    "squares": "square",
    "star": "star",
    "stars": "star",
    "diamond": "diamond",
    "diamonds": "diamond",
    "triangle": "triangle",
    "triangles": "triangle",
    "plus": "plus",
    "arrow": "arrow",
    "arrows": "arrow",
    "arrowhead": "arrow",
    "dot": "dot",
    "dots": "dot",
}
#: matplotlib marker codes and the word for each.
_MARKER_KIND = {
    "o": "dot",
    ".": "dot",
    "x": "cross",
    "X": "cross",
    "s": "square",
    "*": "star",
    "D": "diamond",
    "d": "diamond",
    "^": "triangle",
    "v": "triangle",
    "<": "triangle",
    ">": "triangle",
    "+": "plus",
    "P": "plus",
}


def _drawn_marks(ax):
    """The kinds of mark an Axes draws: scatter and line markers by their shape, and arrows
    (quivers, annotations with an arrow, arrow patches)."""
    from matplotlib.collections import PathCollection
    from matplotlib.markers import MarkerStyle
    from matplotlib.patches import FancyArrow, FancyArrowPatch
    from matplotlib.quiver import Quiver
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    shapes = {}
    for code, kind in _MARKER_KIND.items():
        style = MarkerStyle(code)
        shapes[kind] = shapes.get(kind, []) + [
            style.get_path().transformed(style.get_transform()).vertices
        ]
    marks = set()
    for line in ax.lines:
        marker = line.get_marker()
        if marker not in (None, "", "None", " ") and line.get_visible():
            marks.add(_MARKER_KIND.get(marker, str(marker)))
    for coll in ax.collections:
        if isinstance(coll, PathCollection) and coll.get_paths():
            v = coll.get_paths()[0].vertices
            kinds = [
                k
                for k, vs in shapes.items()
                if any(s.shape == v.shape and np.allclose(s, v) for s in vs)
            ]
            marks.update(kinds or ["unknown marker"])
        elif isinstance(coll, (Quiver, Line3DCollection)):
            marks.add("arrow")  # ax.quiver: 2-D, or 3-D (a collection of arrow lines)
    for child in ax.get_children():
        if isinstance(child, (FancyArrow, FancyArrowPatch)):
            marks.add("arrow")
    for text in ax.texts:
        if getattr(text, "arrow_patch", None) is not None:
            marks.add("arrow")
    return marks


def _example_branch():
    from ftjam.model import EXAMPLE_POSE

    model = ftjam.example_manipulator()
    P = model.platform_origin(EXAMPLE_POSE)
    _, points = model.joint_axes_points(EXAMPLE_POSE)
    return model, P, points, model.branch_jacobians(EXAMPLE_POSE)[0]


def _fig_screws_twist():
    from ftjam.plotting import plot_twist_axis

    _, P, _, J = _example_branch()
    return plot_twist_axis(J[:, 0], P=P, length=0.2, label="joint 1")


def _fig_screws_branch():
    from ftjam.plotting import plot_branch_axes

    _, P, points, J = _example_branch()
    return plot_branch_axes(J, P=P, points=points[0])


def _fig_branch_axes():
    from ftjam.plotting import plot_branch_axes

    rng = np.random.default_rng(7)  # the chapter's made-up branch
    axes = rng.normal(size=(6, 3))
    points = rng.uniform(-0.3, 0.3, size=(6, 3))
    P = np.array([0.0, 0.0, 0.4])
    return plot_branch_axes(ftjam.branch_jacobian(axes, points, P), P=P, points=points, jammed=2)


def _fig_jam_cartoon():
    from ftjam.plotting import plot_jam_cartoon

    return plot_jam_cartoon()


def _fig_branch_dimensions():
    from ftjam.model import EXAMPLE_POSE
    from ftjam.plotting import plot_branch_side_view

    return plot_branch_side_view(ftjam.example_manipulator(), np.asarray(EXAMPLE_POSE))


def _fig_side_view():
    import ftjam.reproduction as rep
    from ftjam.model import EXAMPLE_POSE
    from ftjam.plotting import plot_branch_side_view

    published = {p.key: np.array(p.value) for p in rep.PUBLISHED}
    return plot_branch_side_view(
        ftjam.example_manipulator(),
        EXAMPLE_POSE,
        wrenches=[published["N1"], published["N3"]],
        wrench_labels=["N1", "N3"],
        extra_points={"inward elbow": np.zeros(3)},
    )


def _fig_sym_baseline():
    from ftjam.plotting import plot_baseline_times
    from ftjam.verify import read_baseline

    doc = read_baseline(ROOT / "notebooks" / "data" / "lagrange_baseline.json")
    return plot_baseline_times(doc["rows"], timeout=doc["timeout_seconds"])


#: Figures whose alt text names marks, with the library call that draws them as the chapter
#: calls it: the marks a figure shows are those of its plotting function.
FIGURE_BUILDERS = {
    ("notebooks/screws", "fig-screws-twist"): _fig_screws_twist,
    ("notebooks/screws", "fig-screws-branch"): _fig_screws_branch,
    ("book/branch_velocities", "fig-branch-axes"): _fig_branch_axes,
    ("book/jam", "fig-jam-cartoon"): _fig_jam_cartoon,
    ("book/jam", "fig-branch-dimensions"): _fig_branch_dimensions,
    ("book/example_reconstruction", "fig-side-view"): _fig_side_view,
    ("notebooks/symbolic", "fig-sym-baseline"): _fig_sym_baseline,
}


def _alt_marks(alt):
    return {_MARK_WORDS[w] for w in re.findall(r"[a-z]+", alt.lower()) if w in _MARK_WORDS}


def test_alt_texts_name_only_marks_their_plots_draw(built_book):
    """A "cross at P" where the plot draws a dot, or "arrows" where it draws plain segments:
    every mark an alt text names is one the figure's plotting function draws."""
    problems, naming = [], 0
    for (doc, name), build in FIGURE_BUILDERS.items():
        _, alt = _figure(built_book, doc, name)
        drawn = _drawn_marks(build())
        named = _alt_marks(alt)
        naming += bool(named)
        if named - drawn:
            problems.append(f"{doc} {name}: names {sorted(named - drawn)}, draws {sorted(drawn)}")
    assert not problems, "\n".join(problems)
    assert naming >= 5  # the table still holds figures whose alt texts name marks


def test_the_mark_finder_sees_each_kind_of_mark():
    """The check above can fail: each kind of mark is found where drawn, and only there."""
    import matplotlib.pyplot as plt

    for code, kind in _MARKER_KIND.items():
        fig, ax = plt.subplots()
        ax.scatter([0.0], [0.0], marker=code)
        assert _drawn_marks(ax) == {kind}, code
        ax.cla()
        ax.plot([0.0, 1.0], [0.0, 1.0], marker=code)
        assert _drawn_marks(ax) == {kind}, code
        plt.close(fig)
    _, ax = plt.subplots()
    ax.plot([0.0, 1.0], [0.0, 1.0])
    assert _drawn_marks(ax) == set()
    ax.annotate("", xy=(1, 1), xytext=(0, 0), arrowprops={"arrowstyle": "->"})
    assert _drawn_marks(ax) == {"arrow"}
    assert _alt_marks("a black cross marks P; red arrows") == {"cross", "arrow"}
    assert _alt_marks("segment 3 crossing segment 2") == set()


def test_side_view_alt_text_places_the_inward_elbow_where_the_chapter_computes_it(built_book):
    """Fig. fig-side-view: the inward elbow, printed by the chapter, lies on the far side of P
    from S, as its alt text says."""
    article = _article(built_book, "book/example_reconstruction")
    outputs = " ".join(out.get_text(" ") for out in article.select("div.cell_output pre"))
    inward = re.search(r"joint 2 inward\s+\[\s*(" + _VEC + r")\s*\]", outputs)
    S = re.search(r"at S =\s*\[\s*(" + _VEC + r")\s*\]", outputs)
    assert inward and S, "the chapter no longer prints the inward elbow and S"
    x_in, x_S = _vector(inward.group(1))[0], _vector(S.group(1))[0]
    from ftjam.model import EXAMPLE_POSE

    x_P = EXAMPLE_POSE[3]
    _, alt = _figure(built_book, "book/example_reconstruction", "fig-side-view")
    far_side = "on the far side of the platform centre P" in alt
    between = "between S and the platform centre P" in alt
    assert far_side != between, alt
    assert far_side == bool((x_in - x_P) * (x_S - x_P) < 0), (x_in, x_P, x_S)


def test_baseline_figure_alt_text_is_the_one_written_from_the_stored_run(built_book):
    from ftjam.plotting import baseline_alt_text
    from ftjam.verify import read_baseline

    doc = read_baseline(ROOT / "notebooks" / "data" / "lagrange_baseline.json")
    _, alt = _figure(built_book, "notebooks/symbolic", "fig-sym-baseline")
    assert alt == " ".join(baseline_alt_text(doc["rows"], timeout=doc["timeout_seconds"]).split())


# -- what every chapter has ------------------------------------------------------------------


def _admonition_titles(article):
    return {
        " ".join(t.get_text(" ", strip=True).split())
        for t in article.select("div.admonition > p.admonition-title")
    }


def test_the_introduction_says_which_chapters_have_exercises(built_book):
    """ "Every chapter ... ends with exercises" against the chapters: the introduction names the
    range of chapters with objectives, questions and a summary, and the ones without exercises."""
    intro = _article(built_book, "book/intro")
    paragraph = next(
        (
            p
            for p in intro.find_all("p")
            if "learning" in p.get_text() and "objectives" in p.get_text()
        ),
        None,
    )
    assert paragraph is not None
    linked = []
    for a in paragraph.find_all("a", href=True):
        href = a["href"].split("#")[0]
        doc = str((Path("book") / href).with_suffix("")).replace("\\", "/")
        doc = re.sub(r"^book/\.\./", "", doc)
        linked.append(doc)
    assert len(linked) >= 2, "the introduction does not say which chapters it means"
    docs = toc_documents()
    first, last = docs.index(linked[0]), docs.index(linked[1])
    exceptions = set(linked[2:])
    without, problems = set(), []
    for doc in docs[first : last + 1]:
        article = _article(built_book, doc)
        titles = _admonition_titles(article)
        for needed in ("Learning objectives", "Check your understanding", "Summary"):
            if needed not in titles:
                problems.append(f"{doc}: no {needed!r}")
        if not article.select("div.exercise"):
            without.add(doc)
    assert not problems, "\n".join(problems)
    assert without == exceptions, (
        f"without exercises: {sorted(without)}; named: {sorted(exceptions)}"
    )


# -- geometry stated once --------------------------------------------------------------------


def _alts(article):
    return [" ".join(img.get("alt", "").split()) for img in article.find_all("img")]


def test_no_page_puts_the_spherical_centre_at_the_platform_corner(built_book):
    """The reconstruction puts the spherical centre above the platform corner; no sentence or
    alt text may put it (or the spherical group's axes) at the corner itself."""
    from ftjam.model import EXAMPLE_POSE

    model = ftjam.example_manipulator()
    chain = model.chains(np.asarray(EXAMPLE_POSE))
    assert 1e3 * (chain.centre[0] - chain.P[0]) @ chain.R[0][:, 2] > 0.5  # millimetres above
    wrong = re.compile(
        r"(spherical|\bS\b|joints 4-6|three axes meet)[^.;]{0,80}?\bat the platform corner", re.I
    )
    problems = []
    for doc in toc_documents():
        article = _article(built_book, doc)
        for text in [_prose(article), *_alts(article)]:
            for m in wrong.finditer(" ".join(text.split())):
                problems.append(f"{doc}: {m.group(0)[-90:]!r}")
    assert not problems, "\n".join(problems)


# -- quotations of the paper -------------------------------------------------------------------


def test_the_papers_wording_of_p_r_is_quoted_as_printed(built_book):
    """The book quotes the paper's definition of p_r in the words of Section 4, as
    ftjam.reproduction.PUBLISHED keeps the sentence: the same words on every page."""
    from ftjam.reproduction import PUBLISHED

    source = " ".join(next(p.source for p in PUBLISHED if p.key == "p_r").split())
    quotes, problems = 0, []
    for doc in toc_documents():
        text = " ".join(_prose(_article(built_book, doc)).split())
        for m in re.finditer(r"[\"“]([^\"”]{10,200})[\"”]", text):
            quote = m.group(1)
            if "backup joint" in quote and "with respect to" in quote:
                quotes += 1
                if quote not in source:
                    problems.append(f"{doc}: {quote!r}")
    assert quotes >= 2  # the two chapters that discuss the reading
    assert not problems, "\n".join(problems)


# -- solutions answer their questions ----------------------------------------------------------

#: Phrases that leave a solution's answer to the reader.
_NO_ANSWER = re.compile(r"to answer the question|numbers say which|decide for yourself", re.I)


def test_no_solution_leaves_its_answer_to_the_reader(built_book):
    problems = []
    for doc in toc_documents():
        for sol in _article(built_book, doc).select("div.solution"):
            text = " ".join(_prose(sol).split())
            for m in _NO_ANSWER.finditer(text):
                problems.append(f"{doc}: ...{text[max(0, m.start() - 60) : m.end()]!r}")
    assert not problems, "\n".join(problems)


def test_no_glued_bound_reads_as_zero(built_book):
    """ "No ratio moves by more than 0.0000": a bound glued in a format that shows it as zero
    says nothing; glue it in a format that shows its size."""
    problems = []
    for doc in toc_documents():
        for span in _article(built_book, doc).select("span.pasted-text"):
            if not re.fullmatch(r"\s*[-+]?0\.0+\s*", span.get_text()):
                continue
            before = ""
            for node in span.previous_elements:
                if isinstance(node, str):
                    before = node + before
                    if len(before) > 40:
                        break
            if re.search(r"(more than|less than|at most|below|up to)\s*$", before):
                problems.append(f"{doc}: ...{before[-40:]!r} {span.get_text()}")
    assert not problems, "\n".join(problems)


# -- the method's statements against the code ----------------------------------------------------


def test_the_fragile_band_is_described_as_combine_resolves_it():
    """combine resolves a fragile sense choice by the robust realignment; keeping the given sense
    is the tie rule. No sentence may say the fragile band keeps the given senses."""
    wrong = re.compile(r"fragile band[^.]{0,40}\bkeeps? the given senses?", re.I)
    problems = [
        f"{path.relative_to(ROOT)}: {m.group(0)!r}"
        for path, text in _markdown_sources()
        for m in wrong.finditer(" ".join(text.split()))
    ]
    assert not problems, "\n".join(problems)


def test_the_algorithm_page_says_how_many_equations_and_functions_a_step_has(built_book):
    article = _article(built_book, "book/algorithm")
    text = " ".join(_prose(article).split())
    steps = article.select("div.admonition ol > li")
    assert len(steps) == 10
    counts = []
    for li in steps:
        eqs = {a["href"] for a in li.select("a[href]") if "#equation-" in a["href"]}
        funcs = {a["href"] for a in li.select("a[href]") if "#ftjam." in a["href"]}
        counts.append((len(eqs), len(funcs)))
    if "one equation and one function" in text:
        assert all(c == (1, 1) for c in counts), counts
    assert any(c != (1, 1) for c in counts)  # so the page must not say it


def test_the_location_ranking_is_described_with_the_band_first():
    """StudyResult.ranking orders by the cases restored within the actuator band first; no page
    may say the locations are kept or ranked by log w_opt alone."""
    wrong = re.compile(
        r"(keep|choose|pick) the (one|location) with the largest \$\\log w|the ranking stands",
        re.I,
    )
    problems = [
        f"{path.relative_to(ROOT)}: {m.group(0)!r}"
        for path, text in _markdown_sources()
        for m in wrong.finditer(" ".join(text.split()))
    ]
    assert not problems, "\n".join(problems)


def test_the_singularities_of_J_a_are_told_apart():
    """|det J_a| grows without bound where J_a^-1 loses rank (the platform moves with the
    actuators locked) and vanishes where J_a does: no page may give the locked actuators to a
    singular J_a, nor call the manipulability zero at every singularity."""
    locked = re.compile(r"singular \$J_a\$[^.]{0,80}actuators\s+locked", re.I)
    problems = [
        f"{path.relative_to(ROOT)}: {m.group(0)!r}"
        for path, text in _markdown_sources()
        for m in locked.finditer(" ".join(text.split()))
    ]
    glossary = " ".join((ROOT / "book" / "glossary.md").read_text().split())
    if re.search(r"manipulability[^.]*\.[^.]*Zero at a singularity\.", glossary):
        problems.append("glossary: manipulability 'Zero at a singularity'")
    assert not problems, "\n".join(problems)


def _text_with_code(element):
    """The text of ``element`` without code cells, outputs and math, inline code kept."""
    skip = "pre, div.cell_output, div.cell_input, span.math, div.math"
    return _text_without(element, skip).replace("\u2019", "'")


def test_simulate_jams_default_axis_is_described_as_combines(built_book):
    """The default axis of simulate_jam is combine's s_opt (robust where the paper's sense choice
    is fragile); on the chapter's path it differs from the paper's, so every sentence that names
    the default must say so."""
    from ftjam.recovery import circle_path
    from ftjam.study import study_location

    model = ftjam.example_manipulator()
    poses, times = circle_path(model, n=201, fraction=0.3)
    sim = ftjam.simulate_jam(model, poses, times, branch=0, joint=0, at=3.2, location="A")
    combined = study_location(model, poses, 0, model.backup_locations[0]).combined
    np.testing.assert_allclose(sim.axis, combined.s_opt, atol=1e-12)
    assert combined.fragile
    problems = []
    for doc in toc_documents():
        text = " ".join(_text_with_code(_article(built_book, doc)).split())
        for sentence in re.split(r"(?<=[.;])\s+", text):
            if "the default of" in sentence and "simulate_jam" in sentence:
                if "combine" not in sentence and "robust" not in sentence:
                    problems.append(f"{doc}: {sentence[:140]!r}")
    assert not problems, "\n".join(problems)


# -- the API pages ---------------------------------------------------------------------------


def _public_properties():
    """``(qualified name, docstring)`` of every property of the package's classes."""
    import importlib
    import inspect
    import pkgutil
    from functools import cached_property

    seen, found = set(), []
    for info in pkgutil.walk_packages(ftjam.__path__, "ftjam."):
        module = importlib.import_module(info.name)
        for obj in vars(module).values():
            if not inspect.isclass(obj) or not obj.__module__.startswith("ftjam") or obj in seen:
                continue
            seen.add(obj)
            for name, member in vars(obj).items():
                if isinstance(member, property | cached_property) and member.__doc__:
                    found.append((f"{obj.__qualname__}.{name}", inspect.cleandoc(member.__doc__)))
    return found


def test_no_property_docstring_reads_as_a_type_on_the_api_pages():
    """Napoleon reads a property's first line ``type: text`` as a type and a text: a first
    line with a colon in the middle of a sentence ("Number of cases ... (f > 0): restored or
    marginal") comes out on the API page with its text as the type and the rest as the text."""
    from sphinx.ext.napoleon import Config
    from sphinx.ext.napoleon.docstring import NumpyDocstring

    config = Config(napoleon_use_rtype=False, napoleon_preprocess_types=False)
    properties = _public_properties()
    assert len(properties) > 50  # the package's classes were found
    swapped = [
        name
        for name, doc in properties
        if ":type:" in str(NumpyDocstring(doc, config, what="property", name=name))
    ]
    assert not swapped, swapped


# -- numbering -------------------------------------------------------------------------------


def _code_sources():
    """``(where, line)`` of every line of code that can print or draw a label: the code cells of
    the chapters and notebooks, and the modules that draw, print or show the package's output."""
    for path in sorted((ROOT / "book").glob("*.md")):
        for k, line in enumerate(path.read_text().splitlines(), start=1):
            yield f"{path.name}:{k}", line
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for c, cell in enumerate(json.loads(path.read_text())["cells"]):
            if cell["cell_type"] == "code":
                for line in "".join(cell["source"]).splitlines():
                    yield f"{path.name} cell {c}", line
    package = ROOT / "ftjam"
    modules = [
        *sorted((package / "plotting").rglob("*.py")),
        *sorted((package / "cli").glob("*.py")),
    ]
    modules += [package / "interactive.py", package / "widgets.py"]
    for path in modules:
        for k, line in enumerate(path.read_text().splitlines(), start=1):
            yield f"{path.relative_to(ROOT)}:{k}", line


#: A printed or drawn index shifted to count from 1: ``f"branch {b + 1}"``, ``f"joint {j+1}"``.
_ONE_BASED_LABEL = re.compile(r"\b(branch|joint|leg)(es|s)? \{[^{}]*\+ ?1\}", re.IGNORECASE)


def test_printed_and_drawn_branches_and_joints_count_from_0():
    """The one numbering (README, the notation page): everything the package and the book's code
    print or draw counts from 0, as the command line does; a number counted from 1 is the
    paper's and must say so ("branch 0 (the paper's branch 1)")."""
    found = [
        f"{where}: {line.strip()}"
        for where, line in _code_sources()
        if _ONE_BASED_LABEL.search(line) and "paper's" not in line
    ]
    assert not found, "\n".join(found)


def test_exercises_do_not_refer_to_themselves_by_a_number():
    """sphinx-exercise numbers the exercises across the book: "exercise 1" in a chapter is
    another exercise on the page; an exercise is referred to by its label ({ref}`ex-...`)."""
    numbered = re.compile(r"\bexercises? \d+\b", re.IGNORECASE)
    found = [
        f"{path.name}: {m.group(0)}"
        for path, text in _markdown_sources()
        for m in numbered.finditer(text)
    ]
    found += [
        f"{where}: {line.strip()}" for where, line in _code_sources() if numbered.search(line)
    ]
    assert not found, "\n".join(found)


# -- the notation page -------------------------------------------------------------------------


def _notation_rows():
    """``{symbol: units}`` of the notation page's table (the first and the last column)."""
    rows = {}
    for line in (ROOT / "book" / "notation.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| $") and len(cells) >= 5:
            rows[cells[0]] = cells[-1]
    return rows


def test_the_notation_page_gives_no_pure_number_to_a_quantity_of_mixed_units():
    """N = [m; F] has a moment and a force; B = N^T C R and d = |N^T c_j| mix them with the
    columns' 1 and m: none of them is a pure number ("1"), whatever its norm."""
    rows = _notation_rows()
    for symbol in ("$N$", "$B$", "$d$"):
        assert symbol in rows, sorted(rows)
        assert rows[symbol] not in ("1", "-", ""), (symbol, rows[symbol])
        assert "mixed" in rows[symbol], (symbol, rows[symbol])


def test_no_page_calls_one_tolerance_the_only_one():
    """TOL decides zero and equal, REALIGN_TOL a fragile sense and others their own decisions
    (the table of ftjam.checks): no page or docstring calls one of them the single tolerance."""
    only = re.compile(r"(?<!not )\bthe (single|only|one) tolerance\b", re.IGNORECASE)
    found = [
        f"{path.name}: {m.group(0)}"
        for path, text in _markdown_sources()
        for m in only.finditer(text)
    ]
    for path in sorted((ROOT / "ftjam").rglob("*.py")):
        found += [
            f"{path.relative_to(ROOT)}: {m.group(0)}" for m in only.finditer(path.read_text())
        ]
    assert not found, found


# -- the study, the location search and the cost: prose, captions and alt texts from the data -


def _flat(text):
    """``text`` with its inline math's delimiters dropped and the spaces that the HTML's tags
    leave around glued values closed up: "(u, v) = (-0.078, -0.290) m"."""
    text = text.replace("\\(", "").replace("\\)", "").replace("\u2019", "'")
    text = " ".join(text.split())
    text = re.sub(r"([(\[])\s+", r"\1", text)
    return re.sub(r"\s+([)\],])", r"\1", text)


def _flat_prose(element):
    """The text of ``element`` without code or code outputs, its math flattened (:func:`_flat`)."""
    return _flat(_text_without(element, "pre, div.cell_output, div.cell_input"))


def _cell_outputs(built_book, doc):
    return "\n".join(
        out.get_text()
        for out in _article(built_book, doc).select("div.cell_output pre, div.output pre")
    )


def test_the_studys_marginal_counts_name_the_branches_of_the_table(built_book):
    """The prose's "(marginal cases: m on branch b (the paper's branch b+1), ...)" gives, for
    each branch that the tables print, location A's marginal count of that branch's table (the
    glue once shifted the branches by one and named a branch 3 of three)."""
    outputs = _cell_outputs(built_book, "notebooks/study")
    tables = {}
    for m in re.finditer(r"^branch (\d+) \(the paper's branch \d+\)\n(.*?)^best location", outputs,
                         re.S | re.M):  # fmt: skip
        row = re.search(r"^\S+\s+A\s+R\s+\[[^\]]*\]\s+\d+/\d+\s+(\d+)\s", m.group(2), re.M)
        tables[int(m.group(1))] = int(row.group(1))
    assert sorted(tables) == [0, 1, 2]
    prose = _prose(_article(built_book, "notebooks/study"))
    sentence = re.search(r"marginal cases: (.*?)\)\s*,?\s+and where", prose, re.S)
    assert sentence is not None
    said = {
        int(b): int(n)
        for n, b in re.findall(r"(\d+) on branch (\d+) \(the paper's branch \d+", sentence.group(1))
    }
    assert said == tables


def test_the_study_names_the_mirror_twins_and_the_twin_each_sample_returns():
    """Location A's best axis comes as two mirror twins (the example and the box of poses are
    symmetric in y); the study prints both in the tie rule's order and says which one each of
    its two samples returns, as a fresh computation does."""
    from ftjam.checks import canonical_axis, choose_axis
    from ftjam.model import LOCATION_A
    from ftjam.study import run_study, sample_poses

    text = "".join(
        "".join(c["source"]) + "".join("".join(o.get("text", "")) for o in c.get("outputs", []))
        for c in json.loads((ROOT / "notebooks" / "study.ipynb").read_text())["cells"]
    )
    mirror = np.diag([1.0, -1.0, 1.0])
    res = {
        n: run_study(sample_poses(n, seed=0), branches=[0], locations=[LOCATION_A]).results[0, "A"]
        for n in (300, 2000)
    }
    twins = choose_axis([res[2000].s_opt, mirror @ res[2000].s_opt])
    printed = re.search(r"the twins, in the tie rule's order: \[\[(.*?)\], \[(.*?)\]\]", text)
    assert printed is not None
    for k in (0, 1):
        np.testing.assert_allclose(_vector(printed.group(k + 1)), twins[k], atol=6e-4)
    for n, r in res.items():
        picked = int(np.argmax(np.abs(twins @ canonical_axis(r.s_opt))))
        c_t = len(r.cases.d) // 2  # the poses studied: two active joints per pose
        line = re.search(rf"^{c_t} poses\s+s_opt \[[^\]]*\]: twin (\d)", text, re.M)
        assert line is not None, n
        assert int(line.group(1)) == picked, n


def test_the_cost_tables_kept_column_says_which_cases_it_counts(built_book):
    """The measured table gives how many of each row's cases are sampled (the others are turned
    copies), as the stored benchmark does, and the prose says which rows are the real set (the
    kept column was once called that of the copies beside a row with no copy)."""
    bench = json.loads((ROOT / "book" / "data" / "cost_benchmark.json").read_text())
    rows = {r["K"]: r for r in bench["scaling"]}
    article = _article(built_book, "book/cost")
    (table,) = [t for t in article.select("table") if "kept" in t.get_text()]
    head = [th.get_text(strip=True) for th in table.select("thead th")]
    assert "sampled" in head and "kept" in head
    for tr in table.select("tbody tr"):
        cells = dict(zip(head, (td.get_text(strip=True) for td in tr.select("td")), strict=True))
        r = rows[int(cells["K"].replace(",", ""))]
        assert int(cells["sampled"].replace(",", "")) == r["sampled"]
        assert int(cells["kept"].replace(",", "")) == r["kept"]
    prose = _flat_prose(article)
    real = [K for K, r in sorted(rows.items()) if r["sampled"] == K]
    assert f"At K = {', '.join(f'{K:,}' for K in real)} every case is sampled" in prose
    assert "the kept column is that of the copies;" not in prose


def _region_uv(region, point):
    return (np.asarray(point, dtype=float) - region.origin) @ region.E


def test_location_maps_give_the_optimum_in_the_coordinates_they_draw(built_book):
    """The base triangle's and the hexagon's maps are drawn in (u, v) from the region's centre;
    the optimum the prose gives in the base or world frame is, in (u, v), where the caption puts
    the star (a reader once looked for the world point in the figure)."""
    from ftjam.regions import default_region

    robot, gough = ftjam.example_manipulator(), ftjam.builtin_manipulator("gough-stewart")
    prose = _flat_prose(_article(built_book, "book/where_and_what_kind"))
    base = re.search(r"base frame, is \(([-\d.]+), ([-\d.]+)\) m \(the figure's \(u, v\) = "
                     r"\(([-\d.]+), ([-\d.]+)\) m", prose)  # fmt: skip
    plate = re.search(r"is \(([-\d.]+), ([-\d.]+), ([-\d.]+)\) m in the world frame \(the "
                      r"figure's \(u, v\) = \(([-\d.]+), ([-\d.]+)\) m", prose)  # fmt: skip
    assert base is not None and plate is not None
    x, y, u, v = (float(g) for g in base.groups())
    uv = _region_uv(default_region(robot, "base", 0), [x, y, 0.0])
    np.testing.assert_allclose(uv, [u, v], atol=2e-3)
    *X, u, v = (float(g) for g in plate.groups())
    np.testing.assert_allclose(_region_uv(default_region(gough, 0, 0), X), [u, v], atol=2e-3)
    for name, (u, v) in (("fig-wk-base", base.groups()[2:]), ("fig-wk-gs", plate.groups()[3:])):
        caption, _ = _figure(built_book, "book/where_and_what_kind", name)
        assert f"(u, v) = ({u}, {v}) m" in _flat(caption), (name, caption)


def test_the_location_chapter_types_no_count_or_length_by_hand(built_book):
    """Counts of poses and lengths in the location chapter's prose are glued: no spelled-out
    count ("nineteen sampled ones", "twenty poses") and no length in mm or µm outside a glued
    value."""
    article = BeautifulSoup(str(_article(built_book, "book/where_and_what_kind")), "html.parser")
    for span in article.select("span.pasted-text"):
        span.replace_with("GLUED")
    prose = _prose(article)
    words = re.findall(r"\b(eleven|twelve|\w+teen|twenty|thirty|forty|fifty|hundred)\b", prose,
                       re.IGNORECASE)  # fmt: skip
    assert not words, words
    typed = re.findall(r"\b\d[\d.]*\s?(?:mm|µm)\b", prose)
    assert not typed, typed


def test_the_study_maps_alt_text_and_caption_hold_for_the_maps_data(built_book):
    """The maps of the ratio over (p_x, p_y): the caption's pose count is the mapped poses', the
    alt text types no number but the workspace's bounds and the joints' numbers, and what it
    says holds for the cells drawn (the joint-1 map changes along p_y more than across p_x, the
    joint-3 map varies less than the joint-1 map)."""
    from ftjam.model import LOCATION_A
    from ftjam.plotting.study import binned_ratio_map
    from ftjam.study import DEFAULT_WORKSPACE, run_study, sample_poses

    study = run_study(sample_poses(2000, seed=0), branches=[0], locations=[LOCATION_A])
    r = study.results[0, "A"]
    caption, alt = _figure(built_book, "notebooks/study", "fig-study-maps-xy")
    assert f"{len(study.poses)} poses binned" in caption
    allowed = {0.0, 1.0, 3.0, DEFAULT_WORKSPACE.xy, -DEFAULT_WORKSPACE.xy}
    numbers = {float(x) for x in re.findall(r"(?<![\w.])-?\d+(?:\.\d+)?", alt.replace("-1 ", "1 "))}
    assert numbers <= allowed, sorted(numbers - allowed)
    one = binned_ratio_map(r, study.poses, joint=0)[0]
    three = binned_ratio_map(r, study.poses, joint=2)[0]
    along_py = np.ptp(np.nanmean(one, axis=1))
    across_px = np.ptp(np.nanmean(one, axis=0))
    assert "hardly changes across p_x" in alt and across_px < along_py
    assert "joint-3 map is nearly uniform" in alt and np.nanstd(three) < np.nanstd(one)


def test_the_scaling_figures_alt_text_says_what_the_stored_run_holds(built_book):
    """The timing figure's alt text: the Lagrange approach's points are the c_t at which the
    stored run finished it, its timeout the one stored; no growth "as the square of c_t" is
    claimed that the stored times do not show."""
    stored = json.loads((ROOT / "notebooks" / "data" / "study_benchmark.json").read_text())
    lag = {r["c_t"]: r["status"] for r in stored["comparison"] if r["method"] == "lagrange"}
    _, alt = _figure(built_book, "notebooks/study", "fig-study-scaling")
    ok = [c for c, s in sorted(lag.items()) if s == "ok"]
    timeout = [c for c, s in sorted(lag.items()) if s == "timeout"]
    assert ok == [1] and "single point, at c_t = 1" in alt
    assert f"timed out at c_t = {timeout[0]}" in alt
    assert "square of c_t" not in alt


# -- issue 30, second reading: the parts from the problem to the derivations -------------------
# Items: the combination's equation ranges (3), the numbering of two_jams (4), chapters named, not
# counted (5), where screws are defined (6), the sense of a printed optimal axis (7, 8). The
# reconstruction's resolution and its sensitivity table (1, 2) are checked in test_reproduction.py.


def _toc_sources():
    """``(doc, text)`` of every page of _toc.yml: a chapter whole, a notebook's cell sources."""
    for doc in toc_documents():
        md = ROOT / f"{doc}.md"
        if md.exists():
            yield doc, md.read_text()
            continue
        cells = json.loads((ROOT / f"{doc}.ipynb").read_text())["cells"]
        yield doc, "\n".join("".join(cell["source"]) for cell in cells)


_EQ_ROLE = re.compile(r"\{eq\}`eq-0?(\d+)`")
_EQ_RANGE = re.compile(r"\beqs?\.\s*\(?(\d{1,2})\)?\s*[-\u2013]\s*\(?(\d{1,2})\)?")


def test_the_combinations_equation_ranges_end_at_the_axis_or_at_its_weight():
    """Eqs. (13)-(18) give the axis s_opt (the axis sets, G, the weights, S_w, the realignment
    and the resultant), eq. (19) its ratios f_opt and eq. (20) their product w_opt: a range of
    the combination that ends at (19) names half of the evaluation of s_opt as if it were a step.
    The pages, the library's docstrings and its printed text cite (13)-(18), (19) or (13)-(20)."""
    sources = list(_toc_sources())
    sources += [(str(p.relative_to(ROOT)), p.read_text()) for p in (ROOT / "ftjam").rglob("*.py")]
    problems, ranges = [], 0
    for doc, text in sources:
        text = _EQ_ROLE.sub(lambda m: f"({int(m.group(1))})", text)
        for m in _EQ_RANGE.finditer(text):
            first, last = int(m.group(1)), int(m.group(2))
            ranges += 13 <= first <= 20
            if last == 19 and 13 <= first < 19:
                problems.append(f"{doc}: {m.group(0)}")
    assert ranges > 10  # the pattern still finds the book's ranges
    assert not problems, "\n".join(problems)


_RELATIVE_CHAPTER = re.compile(
    r"\b(next|previous|following|preceding|last|coming)\s+(chapters?|notebooks?|pages?)\b"
    r"|\bchapters?\s+(before|after)\s+this\b",
    re.IGNORECASE,
)


def test_pages_name_the_chapters_they_point_to():
    """A page that says "the next chapter" is wrong as soon as the table of contents changes
    (chapter 1 sent the reader to the planar chapter for the spatial Jacobian): pages name the
    chapter with {doc} or {ref}, in their prose and in the comments of their code."""
    problems = [
        f"{doc}: ...{text[max(0, m.start() - 40) : m.end()]!r}"
        for doc, text in _toc_sources()
        for m in _RELATIVE_CHAPTER.finditer(text)
    ]
    assert not problems, "\n".join(problems)


def test_the_introduction_points_to_where_screws_are_defined():
    """The introduction names the page that defines twists, wrenches, their reciprocal product,
    pitch and screws, and that page defines each (in bold, before the notebook uses them)."""
    intro = (ROOT / "book" / "intro.md").read_text()
    m = re.search(r"screws are\s+defined in \{doc\}`([^`]+)`", " ".join(intro.split()))
    assert m is not None, "the introduction does not say where screws are defined"
    page = (ROOT / "book" / f"{m.group(1)}.md").read_text()
    for term in ("twist", "wrench", "reciprocal product", "pitch", "screw"):
        assert f"**{term}**" in page, f"{m.group(1)} does not define {term}"


#: An optimal axis set equal to +B/|B| (eq. 11 gives only the line +-B^T/|B|).
_AXIS_IS_PLUS_B = re.compile(
    r"\\mathbf\s*\{?a\}?\s*(?:\^\s*\{?\*\}?|_\{?r\}?|_\{?opt\}?)(?:_\{?\d\}?)?\s*=\s*\+?\s*"
    r"B(?:\^\{?T\}?)?\s*/"
)


def test_no_page_equates_a_returned_axis_with_plus_B_over_its_norm():
    """ftjam returns the optimal axis in its canonical sense (ftjam.checks.canonical_axis), which
    is -B^T/|B| as often as +B^T/|B|: a step table or a caption that writes a* = B/|B| beside a
    printed a* = -B/|B| contradicts itself. Pages write +-B^T/|B| and state the sense."""
    problems = [
        f"{doc}: {m.group(0)}"
        for doc, text in _toc_sources()
        for m in _AXIS_IS_PLUS_B.finditer(text)
    ]
    assert not problems, "\n".join(problems)


def test_printed_optimal_axes_say_which_sense_of_B_they_are(built_book):
    """Where a page prints a single-case optimal axis beside eq. (11) (the interactive view, the
    single-case notebook and chapter), the printed line says whether it is +B/|B| or -B/|B|, and
    the axis is in the canonical sense."""
    pages = {
        "notebooks/interactive": "a_r",
        "notebooks/one_failure": "a*",
        "book/single_case": "a_opt",
    }
    for doc, label in pages.items():
        lines = [
            line
            for out in _article(built_book, doc).select("div.cell_output pre")
            for line in out.get_text().splitlines()
            if line.startswith(label) and "B/|B|" in line
        ]
        assert lines, f"{doc} prints no {label} with its sense"
        for line in lines:
            v = _vector(re.search(r"\[([^\]]+)\]", line).group(1).replace(",", " "))
            assert _is_canonical(v), line


def test_two_jams_says_whose_numbering_each_joint_number_is():
    """The chapter on two jams mixes the paper's example (joints counted from 1) with a planar
    branch of its own (joints at A_0, A_1, A_2, counted from 0): every joint number in its prose
    says whose it is, the paper's or the library's, or names the joint's point A_k."""
    text = (ROOT / "book" / "two_jams.md").read_text()
    prose = " ".join(re.sub(r"```\{code-cell\}.*?```", "", text, flags=re.S).split())
    problems = []
    for m in re.finditer(r"\b[Jj]oints? (\d)\b", prose):
        start = max(prose.rfind(". ", 0, m.start()), prose.rfind(": ", 0, m.start()), 0)
        before, after = prose[start : m.start()], prose[m.end() : m.end() + 40]
        if "paper's" in before or "library's" in before:
            continue
        if re.match(r"(?: and \d)? \(at \$A_", after):
            continue
        problems.append(prose[max(0, m.start() - 60) : m.end() + 40])


# -- issue 30, the readers of the chapters from the study to the end: the location ranking
# (item 1), one symbol per quantity (2), the removed column's singular value (3), the stored
# runs' times (4), glued printed values (5), the timing figure's alt text (6), the count of the
# methods (7), f_s near eq. (23) (8), the pruning margin (10), the corner rule (11), the
# --poses default (12), raw equation labels (13) ---------------------------------------------

#: The chapters of the study and after (their sources; other chapters are checked elsewhere).
_LATE_SOURCES = ("book/where_and_what_kind.md", "book/cost.md", "book/after_the_jam.md",
                 "book/notation.md", "book/algorithm.md", "book/glossary.md")  # fmt: skip


def test_the_location_search_ranking_ties_no_partly_restoring_location_at_minus_inf(built_book):
    """Item 1: the ranking of the link search's exercise prints a finite unit-free score for
    every location that restores some case, as the study's ranking does."""
    outputs = _cell_outputs(built_book, "book/where_and_what_kind")
    rows = re.findall(r"^(\d+=?)\s+(\S+(?: on \S+)?)\s+([RP])\s+(\S+)\s+(\S+)\s+(\S+)\s*$",
                      outputs, re.M)  # fmt: skip
    assert len(rows) >= 6, outputs[-2000:]
    assert all(free != "-inf" for *_, free in rows), rows
    assert not [r for r in rows if r[0].endswith("=")], rows


def test_one_symbol_per_quantity_in_the_late_chapters_and_the_notation_page(built_book):
    """Item 2: L is the characteristic length only (the number of branches is n_b), a wrench
    on the platform is W (w is the weights), the zero rule's lever is lambda (c is the pose
    index); the notation page lists them with those meanings."""
    rows = {}
    for tr in _article(built_book, "book/notation").select("table tbody tr"):
        cells = tr.find_all("td")
        rows[" ".join(cells[0].get_text(" ", strip=True).split())] = cells[1].get_text(" ")
    for symbol, meaning in (("L", "characteristic length"), ("\\Phi", "product objective"),
                            ("f_s", "signed ratio"), ("\\alpha_l", "second active joint"),
                            ("\\mathcal W", "wrench"), ("n_b", "number of branches"),
                            ("\\lambda", "lever")):  # fmt: skip
        hits = [m for s, m in rows.items() if re.search(rf"(^|[\s,(]){re.escape(symbol)}\b", s)]
        assert hits and any(meaning in " ".join(m.split()) for m in hits), (symbol, hits)
    assert not [s for s, m in rows.items() if re.match(r"\\\(L\\\)", s) and "branches" in m]
    for path in _LATE_SOURCES:
        text = (ROOT / path).read_text()
        assert "\\mathbf w_b" not in text and "wrench $\\mathbf w$" not in text, path
        assert not re.search(r"[^\\]\bc\\,\\delta", text), path
        assert not re.search(r"\bf_j\b", text), path  # item 8: f_s, defined by eq. (22)


def test_the_removed_column_is_measured_by_a_singular_value_it_has(built_book):
    """Item 3: the 6 x 5 matrix has five singular values, the fifth positive; the page says so
    with the computed value, and does not call its smallest singular value a singularity
    measure."""
    from ftjam.model import EXAMPLE_POSE

    prose = _flat(_prose(_article(built_book, "book/where_and_what_kind")))
    assert "for instance its smallest singular value or" not in prose
    robot = ftjam.example_manipulator()
    Ja = robot.parallel_jacobian(EXAMPLE_POSE)
    sigma5 = [np.linalg.svd(np.delete(Ja, k, axis=1), compute_uv=False)[-1] for k in range(6)]
    text = " ".join(_article(built_book, "book/where_and_what_kind").get_text(" ").split())
    assert "fifth and smallest singular value" in text
    assert f"{min(sigma5):.4f}" in text and min(sigma5) > 0


def test_each_stored_benchmark_time_says_which_run_it_comes_from(built_book):
    """Item 4: the study's benchmark figure and the cost chapter's table come from two stored
    runs; each page gives the other run's time per entry, glued from its file."""
    study_run = json.loads((ROOT / "notebooks" / "data" / "study_benchmark.json").read_text())
    cost_run = json.loads((ROOT / "book" / "data" / "cost_benchmark.json").read_text())
    study = " ".join(_article(built_book, "notebooks/study").get_text(" ").split())
    cost = " ".join(_article(built_book, "book/cost").get_text(" ").split())
    for page in (study, cost):
        assert "study_benchmark.json" in page
        assert f"{1e6 * study_run['literal_seconds_per_entry']:.0f} µs" in page
    assert "cost_benchmark.json" in study
    assert f"{1e6 * cost_run['literal_seconds_per_entry']:.0f} µs" in study
    assert f"load average {cost_run['machine']['load_average']:.1f}" in study


def test_the_nearly_singular_poses_torque_ratio_is_the_printed_one(built_book):
    """Item 5: the prose's torque ratio at the nearly singular pose is the value printed."""
    outputs = _cell_outputs(built_book, "notebooks/own_manipulator")
    printed = re.search(r"\(torque ratio ([\d.]+) there\)", outputs)
    prose = " ".join(_prose(_article(built_book, "notebooks/own_manipulator")).split())
    said = re.search(r"ask the backup at A for ([\d.]+) times", prose)
    assert printed and said and printed.group(1) == said.group(1), (printed, said)


def test_the_timing_figures_alt_text_is_written_from_the_stored_times(built_book):
    """Item 6: the alt text of the methods' timing figure is the one scaling_alt_text writes
    from the stored run (no line is said to rise that falls)."""
    from ftjam.plotting import scaling_alt_text

    stored = json.loads((ROOT / "notebooks" / "data" / "study_benchmark.json").read_text())
    _, alt = _figure(built_book, "notebooks/study", "fig-study-scaling")
    assert alt == " ".join(scaling_alt_text(stored["comparison"]).split())


def test_the_study_counts_the_other_methods_from_the_methods_list(built_book):
    """Item 7: the study's introduction counts the other ways of choosing the axis from
    ftjam.methods.METHODS."""
    from ftjam.methods import METHODS

    words = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")
    prose = " ".join(_prose(_article(built_book, "notebooks/study")).split())
    m = re.search(r"against the (\w+) other ways of choosing the axis", prose)
    assert m and m.group(1) == words[len(METHODS) - 1], m


def test_the_pruning_margin_and_the_corner_rule_are_stated_as_they_hold():
    """Items 10 and 11: the margin grows with log K (no "fixed margin"); the farthest-corner
    rule is stated for polytopes, with what a curved region does."""
    cost = (ROOT / "book" / "cost.md").read_text()
    assert "fixed margin" not in cost and "\\Delta + \\log K" in cost
    wk = (ROOT / "book" / "where_and_what_kind.md").read_text()
    assert "always at a corner of a convex region" not in wk
    assert "has no corners" in wk


def test_the_poses_file_exercise_says_what_the_command_reads(built_book):
    """Item 12: with --poses-file and no --poses the study reads every pose of the file; the
    exercise says so, with the command's default for sampled poses glued."""
    from ftjam.cli.study import DEFAULT_POSES

    prose = " ".join(_prose(_article(built_book, "notebooks/study")).split())
    assert "studies every pose of the file" in prose
    assert f"the default of {DEFAULT_POSES} poses applies only to sampled poses" in prose


def test_no_page_shows_a_raw_equation_label(built_book):
    """Item 13: an equation is cited by its number, never by its label ("(jam-rate)",
    "eq-jam-torque"), in prose or in the code shown."""
    problems = []
    for doc in toc_documents():
        text = _article(built_book, doc).get_text(" ")
        for m in re.finditer(r"\((?:eq-)?jam-[a-z]+\)|\beq-[a-z0-9]+(?:-[a-z0-9]+)*\b", text):
            problems.append(f"{doc}: {text[max(0, m.start() - 40) : m.end() + 10]!r}")
    assert not problems, "\n".join(problems)


# -- the third reading (issue 30): the findings of two fresh readers, each kind a check --------

#: Claims the readers found untrue, each by the page that made it; none may return.
RETIRED_CLAIMS = (
    ("book/where_and_what_kind.md", "not the ranking within one unit"),
    ("book/where_and_what_kind.md", "poor everywhere against good almost everywhere"),
    ("book/after_the_jam.md", "link $k$ the one after the $k$-th joint"),
    ("book/after_the_jam.md", "between joint $k$ and joint $k + 1$"),
    ("book/after_the_jam.md", "its Jacobian becomes singular and Newton's method"),
    ("book/two_jams.md", "a value no pair reaches"),
    ("book/single_case.md", "Every axis the book\nprints goes through this rule"),
    ("notebooks/study.ipynb", "So does the best single axis"),
    ("notebooks/study.ipynb", "the fixed costs hide the growth"),
    ("notebooks/axis_sets.ipynb", "The choice is close to a tie"),
    ("notebooks/one_failure.ipynb", "is a smooth field on the unit sphere"),
    ("notebooks/one_failure.ipynb", "does no work on any rotation about"),
    ("notebooks/own_manipulator.ipynb", "There and the literal"),
)


def _source_text(path):
    """The text of a chapter: a MyST file as it is, a notebook's cells joined."""
    text = (ROOT / path).read_text()
    if path.endswith(".ipynb"):
        text = "\n".join("".join(c["source"]) for c in json.loads(text)["cells"])
    return text


@pytest.mark.parametrize(("path", "claim"), RETIRED_CLAIMS)
def test_no_retired_claim_returns(path, claim):
    assert claim not in _source_text(path)


def test_the_paper_objectives_axis_is_described_as_combines():
    """The location search's objective="paper" scores combine()'s s_opt (robustly realigned),
    not eq. (18) taken literally: the API notes and the chapter say the same."""
    import ftjam.design

    doc = " ".join(ftjam.design.__doc__.split())
    assert "at the paper's ``s_opt(x)`` of eq. (18)" not in doc
    assert "at the library's ``s_opt(x)``" in doc and "paper_s_opt" in doc
    wk = " ".join(_source_text("book/where_and_what_kind.md").split())
    assert '`objective="paper"`, $\\log w_{opt}$ of eq. {eq}`eq-20` at the library\'s' in wk


def test_the_studys_stored_methods_and_growth_are_the_stored_runs(built_book):
    """The study's introduction says how far each method of the stored run got, and its cost
    section gives the paper line's growth against K^2's and best_single's, from the file."""
    stored = json.loads((ROOT / "notebooks" / "data" / "study_benchmark.json").read_text())
    rows = stored["comparison"]
    prose = _flat(_prose(_article(built_book, "notebooks/study")))
    text = _flat(_article(built_book, "notebooks/study").get_text(" "))
    for method in {r["method"] for r in rows} - {"paper"}:
        last = max(r["c_t"] for r in rows if r["method"] == method and r["status"] == "ok")
        said = re.search(rf"{method}[^.;]*? up to ([\d,]+) poses?\b", text)
        assert said and said.group(1) == f"{last:,}", (method, said and said.group(0))

    def sec(c_t, method):
        return next(r["seconds"] for r in rows if r["c_t"] == c_t and r["method"] == method)

    K = {r["c_t"]: r["K"] for r in rows}
    assert f"by a factor of {sec(10_000, 'paper') / sec(1_000, 'paper'):.0f}" in prose
    assert f"{(K[10_000] / K[1_000]) ** 2:.0f}" in prose
    for c_t in (1_000, 10_000):
        assert f"{1e9 * sec(c_t, 'paper') / K[c_t] ** 2:.1f} ns" in prose
    assert f"{sec(10_000, 'best_single') / sec(1_000, 'best_single'):.0f}" in prose


def test_the_best_location_of_each_leg_is_the_printed_one(built_book):
    """The prose's best location per leg is the one the cell prints for that leg."""
    outputs = _cell_outputs(built_book, "notebooks/own_manipulator")
    prose = _flat(_prose(_article(built_book, "notebooks/own_manipulator")))
    printed = re.findall(r"best location of each leg: (\[[^\]]*\])", outputs)
    assert len(printed) >= 3, printed
    for legs_text in printed[1:3]:  # the Gough-Stewart and the 6-RUS
        legs = [s.strip(" '") for s in legs_text.strip("[]").split(",")]
        if len(set(legs)) == 1:
            assert f"{legs[0]} on every branch" in prose
            continue
        for name in dict.fromkeys(legs):
            numbers = [str(i) for i, n in enumerate(legs) if n == name]
            listed = (
                numbers[0] if len(numbers) == 1 else ", ".join(numbers[:-1]) + " and " + numbers[-1]
            )
            assert f"{name} on branch{'es' if len(numbers) > 1 else ''} {listed}" in prose, name


def test_the_worked_examples_counts_add_up_and_match_its_heading(built_book):
    """rail_home's restored, marginal and unrestorable counts are all its cases, and the
    heading's "restored at most poses" holds for them."""
    prose = _flat(_prose(_article(built_book, "book/where_and_what_kind")))
    assert "marginal everywhere against restored at most poses" in prose
    m = re.search(r"restores (\d+) of its (\d+) cases within the band .*? (\d+) are marginal and "
                  r"(\d+) unrestorable", prose)  # fmt: skip
    assert m, "the worked example's counts"
    restored, K, marginal, zero = (int(g) for g in m.groups())
    assert restored + marginal + zero == K and 2 * restored > K


def test_the_equal_sigma_5_are_explained_by_J_as_singular_values(built_book):
    """The six equal sigma_5 of J_a,-j: the page prints J_a's singular values as computed, and
    the interlacing bounds every sigma_5 by J_a's two smallest."""
    from ftjam.model import EXAMPLE_POSE

    Ja = ftjam.example_manipulator().parallel_jacobian(EXAMPLE_POSE)
    sv = np.linalg.svd(Ja, compute_uv=False)
    sigma5 = np.array([np.linalg.svd(np.delete(Ja, k, 1), compute_uv=False)[-1] for k in range(6)])
    assert np.all(sigma5 >= sv[5] * (1 - ftjam.checks.TOL))
    assert np.all(sigma5 <= sv[4] * (1 + ftjam.checks.TOL))
    prose = _flat(_prose(_article(built_book, "book/where_and_what_kind")))
    assert ", ".join(f"{v:.4f}" for v in sv) in prose


def test_the_introduction_lists_every_chapter_beyond_the_paper():
    """The introduction's "How the book is organized" links every chapter of the part "Beyond
    the paper" of _toc.yml (a chapter added there and not here fails)."""
    import yaml

    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    (part,) = [p for p in toc["parts"] if p["caption"] == "Beyond the paper"]
    intro = (ROOT / "book" / "intro.md").read_text()
    section = intro.split("## How the book is organized", 1)[1].split("\n## ", 1)[0]
    beyond = section.split("**Beyond the paper**", 1)[1].split("\n- **", 1)[0]
    for chapter in part["chapters"]:
        name = chapter["file"]
        target = name.removeprefix("book/") if name.startswith("book/") else f"../{name}"
        assert f"{{doc}}`{target}`" in beyond, name
