"""Task poses: the workspace box, the seeded sampler of reachable poses, pose files (CSV)."""

import numpy as np
import pytest

from ftjam.model import example_manipulator
from ftjam.poses import (
    DEFAULT_WORKSPACE,
    POSE_COLUMNS,
    Workspace,
    read_poses,
    sample_poses,
    skip_unreachable,
    unreachable_poses,
)

MODEL = example_manipulator()


@pytest.fixture(scope="module")
def poses():
    return sample_poses(6, seed=3)


# -- sampling ------------------------------------------------------------------------------


def test_sampling_is_reproducible_reachable_and_inside_the_workspace():
    a, b, c = sample_poses(50, seed=4), sample_poses(50, seed=4), sample_poses(50, seed=5)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    assert MODEL.reachable(a).all()
    assert np.all(a >= DEFAULT_WORKSPACE.low) and np.all(a <= DEFAULT_WORKSPACE.high)
    np.testing.assert_array_equal(sample_poses(10, seed=4), a[:10])  # nested prefixes


def test_sampling_rejects_bad_requests():
    with pytest.raises(ValueError, match="c_t must be a positive integer"):
        sample_poses(0)
    with pytest.raises(ValueError, match="reachable"):
        sample_poses(5, workspace=Workspace(z=(2.0, 3.0)))
    with pytest.raises(ValueError, match="z must be a pair"):
        Workspace(z=(0.5, 0.3))


# -- pose files ----------------------------------------------------------------------------


def _csv_row(pose):
    return ",".join(repr(float(x)) for x in pose)


def test_read_poses_round_trip_with_and_without_header(tmp_path, poses):
    f = tmp_path / "poses.csv"
    lines = ["# task poses", ",".join(POSE_COLUMNS)] + [_csv_row(p) for p in poses]
    f.write_text("\n".join(lines) + "\n\n")
    np.testing.assert_array_equal(read_poses(f), poses)
    g = tmp_path / "bare.csv"
    g.write_text("\n".join(lines[2:]))
    np.testing.assert_array_equal(read_poses(g), poses)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "holds no pose"),
        ("# nothing\n", "holds no pose"),
        ("1,2,3\n", r"line 1: a pose needs 6 fields .* got 3"),
        ("0,0,0,0,0,0.4\n0,0,0,0,x,0.4\n", "line 2: not a number"),
        ("0,0,0,0,nan,0.4\n", "line 1: poses must be finite"),
        ("a,b,c,d,e,f\n0,0,0,0,0,0.4\n", "line 1: the header must be"),
    ],
)
def test_read_poses_errors_name_the_line(tmp_path, text, message):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ValueError, match=message):
        read_poses(f)


def test_read_poses_missing_file(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        read_poses(tmp_path / "none.csv")


def test_read_poses_accepts_a_byte_order_mark_and_quoted_numbers(tmp_path, poses):
    f = tmp_path / "spreadsheet.csv"
    quoted = [",".join(f'"{float(x)!r}"' for x in p) for p in poses]
    f.write_text("\ufeff" + ",".join(POSE_COLUMNS) + "\n" + "\n".join(quoted), encoding="utf-8")
    np.testing.assert_array_equal(read_poses(f), poses)
    g = tmp_path / "quoted-header.csv"
    g.write_text(",".join(f'"{c}"' for c in POSE_COLUMNS) + "\n" + _csv_row(poses[0]))
    np.testing.assert_array_equal(read_poses(g), poses[:1])


def test_a_second_header_row_is_a_bad_number_not_a_bad_header(tmp_path):
    f = tmp_path / "two-headers.csv"
    f.write_text(",".join(POSE_COLUMNS) + "\n" + ",".join(POSE_COLUMNS) + "\n")
    with pytest.raises(ValueError, match="line 2: not a number"):
        read_poses(f)


@pytest.mark.parametrize("bad", [None, 3.0, {"f": 1}])
def test_read_poses_rejects_a_non_path(bad):
    with pytest.raises(ValueError, match="path must be a file path"):
        read_poses(bad)


def test_a_quote_left_open_names_its_line(tmp_path):
    f = tmp_path / "open-quote.csv"
    f.write_text('0,0,0,0,0,0.4\n0,0,0,0,0,"0.4\n0,0,0,0,0,0.4\n')
    with pytest.raises(ValueError, match="line 2: a quote is not closed"):
        read_poses(f)


# -- the poses a model cannot reach --------------------------------------------------------


def _file_with_unreachable_rows(tmp_path, poses):
    """A poses file with a header, a comment, a blank line and two unreachable rows."""
    far = [0, 0, 0, 0, 0, 2.0]
    rows = [",".join(POSE_COLUMNS), "# two poses, a pose too high, a blank line"]
    rows += [",".join(map(repr, poses[0].tolist())), ",".join(map(repr, far)), ""]
    rows += [",".join(map(repr, poses[1].tolist())), ",".join(map(repr, far))]
    path = tmp_path / "poses.csv"
    path.write_text("\n".join(rows) + "\n")
    return path


def test_read_poses_gives_each_poses_line_in_the_file(tmp_path, poses):
    path = _file_with_unreachable_rows(tmp_path, poses)
    read, lines = read_poses(path, lines=True)
    np.testing.assert_array_equal(read, read_poses(path))
    # the header (1), the comment (2) and the blank line (5) count, as a text editor counts
    assert lines.tolist() == [3, 4, 6, 7]
    assert path.read_text().splitlines()[lines[1] - 1].endswith(",2.0")


def test_unreachable_poses_name_their_line_and_every_failing_branch(tmp_path, poses):
    path = _file_with_unreachable_rows(tmp_path, poses)
    read, lines = read_poses(path, lines=True)
    bad = unreachable_poses(MODEL, read, lines)
    assert [(b.index, b.line) for b in bad] == [(1, 4), (3, 7)]
    per_branch = MODEL.reachable(read, per_branch=True)
    for b in bad:
        assert [i for i, _ in b.branches] == np.flatnonzero(~per_branch[b.index]).tolist()
        assert b.where() == f"line {b.line}" and b.pose == (0.0, 0.0, 0.0, 0.0, 0.0, 2.0)
        # branches failing for one reason are named together
        assert b.reason().startswith("branches 0, 1, 2 unreachable")
    doc = bad[0].to_dict()
    assert doc["line"] == 4 and [d["branch"] for d in doc["branches"]] == [0, 1, 2]
    assert unreachable_poses(MODEL, read[[0, 2]]) == ()
    (no_line,) = unreachable_poses(MODEL, read[:2])
    assert no_line.line is None and no_line.where() == "pose 1"


def test_skip_unreachable_keeps_the_others_in_order(tmp_path, poses):
    path = _file_with_unreachable_rows(tmp_path, poses)
    read, lines = read_poses(path, lines=True)
    kept, skipped = skip_unreachable(MODEL, read, lines)
    np.testing.assert_array_equal(kept, read[[0, 2]])
    assert [s.line for s in skipped] == [4, 7]
    with pytest.raises(ValueError, match="no pose of the 2 given is reachable by paper-3rrrs"):
        skip_unreachable(MODEL, read[[1, 3]], lines[[1, 3]])
    with pytest.raises(ValueError, match=r"lines must have shape \(4,\)"):
        unreachable_poses(MODEL, read, lines[:2])
