"""Pictures that move: the frames drawn, the offline HTML, and its controls in a browser."""

from __future__ import annotations

import html as html_module
import re
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from test_book import check_page

import ftjam
from ftjam.plotting.animation import (
    MAX_FRAMES,
    MAX_HTML_BYTES,
    animate_jam,
    animation_html,
    frame_indices,
    jam_animation_html,
    jam_title,
    plot_jam_frame,
    plot_jam_pose,
    plot_jam_series,
    plot_jam_strip,
)
from ftjam.recovery import circle_path, planar_circle_path, simulate_jam, simulate_planar_jam

matplotlib.use("Agg")

MODEL = ftjam.example_manipulator()
_POSES, _TIMES = circle_path(MODEL, n=61)
SIM = simulate_jam(MODEL, _POSES, _TIMES, branch=0, joint=0, at=_TIMES[30], location="link1_mid")
ROBOT = ftjam.Planar3RRR()
_PP, _PT = planar_circle_path(ROBOT, n=41)
PLANAR = simulate_planar_jam(ROBOT, _PP, _PT, at=_PT[20], point=[0.25, -0.05])

#: Any URL that a page would load: a src or href to http(s) or a protocol-relative address.
EXTERNAL = re.compile(r"(?:src|href)\s*=\s*[\"']?\s*(?:https?:)?//", re.I)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


def _gids(ax):
    return {a.get_gid() for a in [*ax.lines, *ax.collections] if a.get_gid()}


def test_frame_indices_hold_the_jam_and_the_ends():
    for sim in (SIM, PLANAR):
        for n in (3, 7, 40):
            idx = frame_indices(sim, n)
            assert idx[0] == 0 and idx[-1] == sim.T - 1 and sim.jam_index in idx
            assert len(idx) == n and np.all(np.diff(idx) > 0)
    assert frame_indices(SIM, 80).tolist() == list(range(61))  # a short path: every instant
    with pytest.raises(ValueError, match=f"frames must be at most MAX_FRAMES = {MAX_FRAMES}"):
        frame_indices(SIM, MAX_FRAMES + 1)
    with pytest.raises(ValueError, match="frames must be a positive integer"):
        frame_indices(SIM, 0)


def test_the_pose_marks_the_jam_and_the_released_backup_only_after_the_jam():
    before = plot_jam_pose(SIM, 10)
    assert "jammed joint" not in _gids(before) and "backup link" not in _gids(before)
    after = plot_jam_pose(SIM, 45)
    assert {"jammed joint", "backup link", "backup", "backup axis", "trace"} <= _gids(after)
    # the backup is drawn where the simulation puts it, and the jammed joint at its point
    backup = next(c for c in after.collections if c.get_gid() == "backup")
    np.testing.assert_allclose(np.ravel(backup._offsets3d), SIM.backup_points[45], atol=1e-12)
    jammed = next(c for c in after.collections if c.get_gid() == "jammed joint")
    frozen = SIM.chain.kinematics(
        SIM.chain.theta(SIM.backup_angle[45:46], SIM.joint_values[45:46, 0])
    ).frozen[0]
    np.testing.assert_allclose(np.ravel(jammed._offsets3d), frozen, atol=1e-12)
    # the trace is the platform point's path up to the instant
    trace = next(ln for ln in after.lines if ln.get_gid() == "trace")
    np.testing.assert_allclose(np.array(trace.get_data_3d()).T, _POSES[:46, 3:])
    assert "backup at" in after.get_title() and "t = " in after.get_title()


def test_the_planar_pose_turns_the_backup_body_about_its_point():
    ax = plot_jam_pose(PLANAR, 35)
    body = next(ln for ln in ax.lines if ln.get_gid() == "backup link")
    A, Q, E = np.array(body.get_xydata())
    np.testing.assert_allclose(Q, PLANAR.backup_point)
    np.testing.assert_allclose(A, PLANAR.joint_points[35, 0, 0])
    assert "jammed joint" in _gids(ax)
    with pytest.raises(ValueError, match="ax must be a 2-D Axes"):
        plot_jam_pose(PLANAR, 3, ax=plot_jam_pose(SIM, 3))


def test_series_have_a_cursor_at_the_instant_and_the_jam():
    ax = plot_jam_series(SIM, "det_ratio", k=40)
    cursor = next(ln for ln in ax.lines if ln.get_gid() == "cursor")
    assert cursor.get_xdata()[0] == SIM.times[40]
    jam = next(ln for ln in ax.lines if ln.get_gid() == "jam")
    assert jam.get_xdata()[0] == SIM.jam_time
    curve = next(ln for ln in ax.lines if ln.get_gid() == "det_ratio")
    np.testing.assert_array_equal(curve.get_ydata(), SIM.det_ratio)
    rates = plot_jam_series(SIM, "rates")
    backup = next(ln for ln in rates.lines if ln.get_gid() == "backup rate")
    y = backup.get_ydata()
    assert np.isnan(y[: SIM.jam_index]).all()
    np.testing.assert_array_equal(y[SIM.jam_index :], SIM.backup_rate[SIM.jam_index :])
    with pytest.raises(ValueError, match="quantity must be 'det_ratio' or 'rates'"):
        plot_jam_series(SIM, "torques")


def test_frame_and_strip_layouts():
    top, mid, low = plot_jam_frame(SIM, 40)
    assert top.name == "3d" and mid.name == low.name == "rectilinear"
    axes = plot_jam_strip(SIM, 4)
    assert len(axes) == 5
    cursors = [ln.get_xdata()[0] for ln in axes[-1].lines if ln.get_gid() == "cursor"]
    np.testing.assert_array_equal(cursors, SIM.times[frame_indices(SIM, 4)])
    with pytest.raises(ValueError, match="frames must be at least 2"):
        plot_jam_strip(SIM, 1)
    with pytest.raises(ValueError, match="sim must be a JamSimulation or a PlanarJamSimulation"):
        plot_jam_pose("sim", 0)


HEXAGLIDE = ftjam.load_manipulator(Path(__file__).parent / "data" / "hexaglide-6pus.toml")
_HP, _HT = circle_path(HEXAGLIDE, n=21)
SLIDER = simulate_jam(HEXAGLIDE, _HP, _HT, branch=0, joint=0, at=_HT[8], location="rod_slide")
GS = ftjam.builtin_manipulator("gough-stewart")
_GP, _GT = circle_path(GS, n=21)
LEG = simulate_jam(GS, _GP, _GT, branch=0, joint=2, at=_GT[8], location="base_out")


def test_a_slider_is_drawn_as_a_rail_with_its_carriage_displaced_along_it():
    ax = plot_jam_pose(SLIDER, 15)
    assert {"backup rail", "backup"} <= _gids(ax) and "backup axis" not in _gids(ax)
    carriage = next(c for c in ax.collections if c.get_gid() == "backup")
    expected = SLIDER.backup_points[15] + SLIDER.backup_value[15] * SLIDER.backup_axes[15]
    np.testing.assert_allclose(np.ravel(carriage._offsets3d), expected, atol=1e-12)
    assert abs(SLIDER.backup_value[15]) > 1e-4  # the carriage is off the rail's point
    assert "slider at" in ax.get_title() and " mm" in ax.get_title()


def test_a_branch_starting_with_a_slider_is_drawn_from_the_zero_of_its_rail():
    """No base point in the description: the branch starts where its rail reads zero, on the
    slider's line through its carriage, not at the origin."""
    lines = SLIDER.branch_polylines()
    for i in range(HEXAGLIDE.n_branches):
        base = lines[i][0, 0]
        np.testing.assert_allclose(base, HEXAGLIDE.base_points[i], atol=1e-15)
        assert np.linalg.norm(base) > 0.5
        carriage = HEXAGLIDE.chains(HEXAGLIDE.home_pose).points[i, 1]
        u = HEXAGLIDE.chains(HEXAGLIDE.home_pose).axes[i, 0]
        # the carriage is the rail's zero moved along the axis by the home reading
        np.testing.assert_allclose(carriage, base + 0.3 * u, atol=1e-6)


def test_every_figure_is_titled_with_the_model_branch_joint_location_and_axis():
    for sim in (SIM, SLIDER, LEG):
        fig = plot_jam_frame(sim, 12)[0].figure
        title = fig._suptitle.get_text().replace("\n", " ")
        assert title.startswith(f"{sim.model.name}: joint {sim.joint} of branch {sim.branch}")
        assert f" at {sim.location.name} (link " in title and "axis [" in title
        strip = plot_jam_strip(sim, 3)[0].figure
        assert strip._suptitle.get_text() == fig._suptitle.get_text().replace("\n", " ")
    assert "slider at rod_slide" in plot_jam_strip(SLIDER, 2)[0].figure._suptitle.get_text()


def test_a_jam_of_the_papers_example_is_titled_with_the_papers_numbers_too():
    """The notation page's rule: the example's branch and joint 0-based, then the paper's."""
    title = jam_title(SIM)
    assert title.startswith(
        "paper-3rrrs: joint 0 of branch 0 (the paper's joint 1 of its branch 1) jams at t = "
    )
    assert "the paper's" not in jam_title(LEG)  # the Gough-Stewart is not the paper's


def test_the_rates_have_a_legend_with_units_and_the_backup_its_own_axis_if_its_unit_differs():
    ax = plot_jam_series(LEG, "rates")  # a leg in m/s, a revolute backup in rad/s
    labels = ax.get_legend().get_texts()
    assert [t.get_text() for t in labels] == [
        "other actuators",
        "jammed joint, healthy [m/s]",
        "backup [rad/s]",
    ]
    twin = [a for a in ax.figure.axes if a is not ax and a.bbox.bounds == ax.bbox.bounds]
    assert len(twin) == 1 and twin[0].get_ylabel() == "backup [rad/s]"
    assert ax.get_ylabel() == "rates [m/s]"
    ax = plot_jam_series(SLIDER, "rates")  # a slider for a slider: one unit, one axis
    assert [t.get_text() for t in ax.get_legend().get_texts()][-1] == "backup [m/s]"
    assert len(ax.figure.axes) == 1


def test_the_det_ratio_panel_holds_pure_numbers_before_and_after_the_jam():
    ax = plot_jam_series(LEG, "det_ratio")  # the ratio of a leg and a revolute backup: metres
    curve = next(ln for ln in ax.lines if ln.get_gid() == "det_ratio")
    np.testing.assert_array_equal(curve.get_ydata(), LEG.unit_free_det_ratio)
    assert "unit-free" in ax.get_ylabel() and "[m]" not in ax.get_ylabel()
    k = LEG.jam_index
    assert curve.get_ydata()[k] == pytest.approx(LEG.det_ratio[k] / GS.length_scale)


def test_the_alt_text_is_written_from_the_plotted_numbers():
    from ftjam.plotting.animation import jam_alt_text

    alt = jam_alt_text(SIM, 4)
    k = SIM.jam_index
    after = SIM.det_ratio[k:]
    for x in (SIM.det_ratio[k], np.nanmin(after), np.nanmax(after)):
        assert f"{x:.3g}" in alt
    assert alt.startswith("4 drawings of the manipulator") and "Every instant" in alt
    page = jam_animation_html(SIM, frames=3, dpi=20)
    assert f'<img alt="{html_module.escape(jam_alt_text(SIM), quote=True)}" id=' in page


# --------------------------------------------------------------------------------------
# The HTML
# --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def html():
    return jam_animation_html(SIM, frames=12, dpi=40)


def test_the_html_holds_every_frame_and_nothing_from_the_network(html):
    frames = re.findall(r'frames\[(\d+)\] = "data:image/png;base64,', html)
    assert [int(k) for k in frames] == list(range(12))
    assert EXTERNAL.search(html) is None and "http://" not in html and "https://" not in html
    assert "font-awesome" not in html and 'class="fa' not in html
    assert html.count("<svg") == 9  # one inline icon per button
    assert len(html.encode()) < MAX_HTML_BYTES
    assert "@media print" in html and html.startswith('<div class="ftjam-animation">')


def test_the_html_is_the_same_for_the_same_animation(html):
    again = jam_animation_html(SIM, frames=12, dpi=40)
    assert again == html
    ident = re.search(r'id="_anim_img([0-9a-f]+)"', html).group(1)
    assert len(ident) == 32 and html.count(ident) >= 5


def test_the_html_of_a_planar_animation_and_of_matplotlibs_template():
    anim = animate_jam(PLANAR, frames=5, dpi=30)
    assert anim.ftjam_frames.tolist() == frame_indices(PLANAR, 5).tolist()
    out = animation_html(anim, fps=4, default_mode="once")
    assert out.count("data:image/png;base64,") == 5 and EXTERNAL.search(out) is None
    # the raw template does load its icons from a CDN: the test above can fail
    import matplotlib.pyplot as plt

    raw = animate_jam(PLANAR, frames=2, dpi=20)
    assert EXTERNAL.search(raw.to_jshtml()) is not None
    plt.close(raw._fig)
    with pytest.raises(ValueError, match="default_mode must be 'loop', 'once' or 'reflect'"):
        animation_html(anim, default_mode="bounce")


def test_an_animation_larger_than_the_limit_is_refused(monkeypatch):
    import ftjam.plotting.animation as animation

    monkeypatch.setattr(animation, "MAX_HTML_BYTES", 20_000)
    with pytest.raises(ValueError, match="more than MAX_HTML_BYTES = 20000: use fewer frames"):
        jam_animation_html(PLANAR, frames=4, dpi=30)


#: Injected into the page: steps the animation with its buttons, plays it, records console
#: errors and failed loads, and prints the report for ``check_page``.
_STEP_SCRIPT = r"""<script>
(function () {
  var errors = [];
  var original = console.error;
  console.error = function () {
    errors.push(Array.prototype.join.call(arguments, " "));
    original.apply(console, arguments);
  };
  window.addEventListener("error", function (e) {
    var t = e.target;
    errors.push(t && t !== window ? "failed to load " + (t.src || t.href) : "error " + e.message);
  }, true);
  function report(out) {
    var pre = document.createElement("pre");
    pre.id = "ftjam-browser-check";
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  }
  window.addEventListener("load", function () {
    setTimeout(function () {
      var out = {errors: errors, animations: []};
      var pending = 0;
      document.querySelectorAll(".animation").forEach(function (div) {
        var img = div.querySelector("img"), slider = div.querySelector("input[type=range]");
        var anim = window["anim" + img.id.replace("_anim_img", "")];
        var buttons = {}, steps = [], icons = [];
        div.querySelectorAll(".anim-buttons button").forEach(function (b) {
          buttons[b.title] = b;
          var svg = b.querySelector("svg"), box = svg ? svg.getBoundingClientRect() : null;
          icons.push({title: b.title, width: box ? box.width : 0, height: box ? box.height : 0});
        });
        function state(label) {
          steps.push({label: label, frame: anim.current_frame, slider: parseInt(slider.value),
                      shown: img.src === anim.frames[anim.current_frame].src});
        }
        state("start");
        ["Next frame", "Next frame", "Previous frame", "Last frame", "First frame"]
          .forEach(function (t) { buttons[t].click(); state(t); });
        slider.value = 2;
        slider.dispatchEvent(new Event("input"));
        state("slider");
        var result = {frames: anim.frames.length, steps: steps, icons: icons,
                      width: img.naturalWidth};
        out.animations.push(result);
        pending += 1;
        buttons["First frame"].click();
        buttons["Play"].click();
        setTimeout(function () {
          result.played = anim.current_frame;
          buttons["Pause"].click();
          pending -= 1;
          if (pending === 0) { report(out); }
        }, 1500);
      });
      if (pending === 0) { report(out); }
    }, 300);
  });
})();
</script>"""


def _check_in_chromium(chromium, page, tmp_path):
    text = page.read_text()
    page.write_text(text.replace("<head>", "<head>\n" + _STEP_SCRIPT, 1))
    report = check_page(chromium, page, Path(tmp_path) / "profile")
    assert "error" not in report, report
    return report


def _assert_steps(anim, frames):
    assert anim["frames"] == frames and anim["width"] > 0
    labels = [(s["label"], s["frame"], s["slider"]) for s in anim["steps"]]
    assert labels == [
        ("start", 0, 0),
        ("Next frame", 1, 1),
        ("Next frame", 2, 2),
        ("Previous frame", 1, 1),
        ("Last frame", frames - 1, frames - 1),
        ("First frame", 0, 0),
        ("slider", 2, 2),
    ]
    assert all(s["shown"] for s in anim["steps"])  # the image shows the frame
    assert len(anim["icons"]) == 9
    assert all(i["width"] > 0 and i["height"] > 0 for i in anim["icons"]), anim["icons"]
    assert anim["played"] > 0  # Play advanced the frames


@pytest.mark.browser
def test_the_controls_step_the_frames_offline_in_chromium(chromium, tmp_path, html):
    page = tmp_path / "animation.html"
    head = "<!DOCTYPE html>\n<html><head><meta charset='utf-8'></head><body>\n"
    page.write_text(head + html + "</body></html>\n")
    report = _check_in_chromium(chromium, page, tmp_path)
    assert report["errors"] == []
    assert len(report["animations"]) == 1
    _assert_steps(report["animations"][0], 12)


CHAPTER = "book/after_the_jam"


def test_the_chapter_page_holds_the_animations_offline(built_book):
    page = (built_book / f"{CHAPTER}.html").read_text()
    blocks = page.split('<div class="ftjam-animation">')[1:]
    assert len(blocks) >= 2, "the chapter shows no animation"
    for block in blocks:
        assert block.count("data:image/png;base64,") >= 10
        assert len(block.encode()) < MAX_HTML_BYTES
    for url in re.findall(r"(?:src|href)=\"([^\"]+)\"", page):
        assert not re.match(r"(https?:)?//", html_module.unescape(url)), url
    assert "font-awesome" not in page


@pytest.mark.browser
def test_the_chapters_animations_play_offline_in_chromium(built_book, chromium, tmp_path):
    """The controls step the frames in the built chapter, which adds no console error to those
    that every page of the book's theme prints (measured on a chapter without animations)."""
    import shutil

    site = tmp_path / "html"
    shutil.copytree(built_book, site)
    report = _check_in_chromium(chromium, site / f"{CHAPTER}.html", tmp_path / "chapter")
    baseline = _check_in_chromium(chromium, site / "book" / "jam.html", tmp_path / "baseline")
    assert baseline["animations"] == []
    added = [e for e in report["errors"] if e not in baseline["errors"]]
    assert added == [], added
    assert len(report["animations"]) >= 2
    for anim in report["animations"]:
        _assert_steps(anim, anim["frames"])


def test_the_chapters_strip_alt_texts_are_the_ones_written_from_their_data():
    """The alt texts of the chapter's three strips are :func:`jam_alt_text` of the simulations
    the chapter draws (its cells' arguments, repeated here): a curve that changes changes them."""
    from ftjam.plotting.animation import jam_alt_text

    text = (Path(__file__).parents[1] / f"{CHAPTER}.md").read_text()

    def alt(name):
        block = re.search(r"name: " + name + r"\n(?:.*\n)*?    alt: >-\n((?:      .*\n)+)", text)
        return " ".join(line.strip() for line in block.group(1).splitlines())

    pp, pt = planar_circle_path(ROBOT, n=121)
    planar = simulate_planar_jam(ROBOT, pp, pt, branch=0, at=5.0, point=[0.25, -0.05])
    poses, times = circle_path(MODEL, n=201, fraction=0.3)
    ex = simulate_jam(MODEL, poses, times, branch=0, joint=0, at=3.2, location="A")
    pg, tg = circle_path(GS, n=201)
    leg = simulate_jam(GS, pg, tg, branch=0, joint=2, at=5.0, location="base_out")
    for name, sim in [
        ("fig-aj-planar-strip", planar),
        ("fig-aj-example-strip", ex),
        ("fig-aj-gs-strip", leg),
    ]:
        assert alt(name) == jam_alt_text(sim, 4), name
