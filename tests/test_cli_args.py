"""``ftjam.cli._args``: the argument types, options and checks that the commands share."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

import ftjam
from ftjam.cli import _args


class _Refused(Exception):
    """What the test parser raises in place of exiting."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise _Refused(message)


@pytest.fixture
def parser():
    return _Parser(prog="test")


@pytest.mark.parametrize(
    ("kind", "text", "value"),
    [
        (_args.positive_int, "3", 3),
        (_args.seed, "0", 0),
        (_args.index, "0", 0),
        (_args.positive_float, "0.5", 0.5),
        (_args.finite_float, "-2.5", -2.5),
    ],
)
def test_the_types_accept_good_values(kind, text, value):
    assert kind(text) == value


@pytest.mark.parametrize(
    ("kind", "text", "message"),
    [
        (_args.positive_int, "0", "must be a positive integer, got 0"),
        (_args.positive_int, "x", "must be an integer, got 'x'"),
        (_args.positive_int, "1.5", "must be an integer, got '1.5'"),
        (_args.seed, "-1", "must be a non-negative integer (a seed), got -1"),
        (_args.index, "-1", "must be a non-negative integer (0-based), got -1"),
        (_args.index, "x", "must be an integer, got 'x'"),
        (_args.positive_float, "0", "must be a positive number, got 0"),
        (_args.positive_float, "inf", "must be a positive number, got inf"),
        (_args.positive_float, "nan", "must be a positive number, got nan"),
        (_args.positive_float, "x", "must be a number, got 'x'"),
        (_args.finite_float, "nan", "must be a finite number, got nan"),
        (_args.finite_float, "-inf", "must be a finite number, got -inf"),
        (_args.finite_float, "soon", "must be a number, got 'soon'"),
    ],
)
def test_the_types_refuse_bad_values_saying_why(kind, text, message):
    with pytest.raises(argparse.ArgumentTypeError) as exc:
        kind(text)
    assert str(exc.value) == message


def test_the_types_keep_their_names():
    for name in ("positive_int", "seed", "index", "positive_float", "finite_float"):
        kind = getattr(_args, name)
        assert kind.__name__ == name and kind.__doc__


def test_the_shared_options_parse_and_name_themselves_in_errors(parser):
    _args.add_model(parser)
    _args.add_count(parser, "--poses", "poses")
    _args.add_seed(parser, "seed of the poses")
    _args.add_json(parser)
    _args.add_no_progress(parser)
    args = parser.parse_args(["--poses", "4", "--json"])
    assert args.model.name == _args.DEFAULT_MODEL and args.poses == 4 and args.seed == 0
    assert args.json and not args.no_progress
    for argv, message in [
        (["--poses", "0"], "argument --poses: must be a positive integer, got 0"),
        (["--seed", "-2"], "argument --seed: must be a non-negative integer (a seed), got -2"),
        (["--model", "robot-x"], "argument --model: 'robot-x' is neither a manipulator"),
    ]:
        with pytest.raises(_Refused) as exc:
            parser.parse_args(argv)
        assert str(exc.value).startswith(message)


def test_add_model_may_keep_the_name(parser):
    _args.add_model(parser, "the model", load=False)
    assert parser.parse_args(["--model", "robot-x"]).model == "robot-x"
    assert parser.parse_args([]).model == _args.DEFAULT_MODEL


def test_add_count_passes_further_keywords_and_add_output_checks_the_file(parser, tmp_path):
    _args.add_count(parser, "--scaling", "cases", default=[10], metavar="K", nargs="+")
    _args.add_output(parser, "--output", "where", metavar="FILE")
    args = parser.parse_args(["--scaling", "3", "5", "--output", str(tmp_path / "a.json")])
    assert args.scaling == [3, 5] and args.output.endswith("a.json")
    assert parser.parse_args([]).scaling == [10] and parser.parse_args([]).output is None
    with pytest.raises(_Refused, match="argument --output: .* is a directory, not a file"):
        parser.parse_args(["--output", str(tmp_path)])
    assert "--scaling K [K ...]" in parser.format_help()
    assert "--output FILE" in parser.format_help()


def test_the_options_keep_the_default_metavar_when_asked(parser):
    _args.add_count(parser, "--max-poses", "poses", default=5, metavar=None)
    _args.add_seed(parser, "seed", default=7, metavar=None)
    _args.add_output(parser, "--output", "where")
    text = parser.format_help()
    assert "--max-poses MAX_POSES" in text and "--seed SEED" in text and "--output OUTPUT" in text
    assert parser.parse_args([]).seed == 7


def test_distinct_refuses_a_repeated_value(parser):
    assert _args.distinct(parser, None, "--branches") is None
    assert _args.distinct(parser, [0, 1], "--branches") == [0, 1]
    with pytest.raises(_Refused, match="argument --branches: 0 is given more than once"):
        _args.distinct(parser, [0, 1, 0], "--branches")


def test_check_branch_names_the_option_and_the_model(parser):
    model = ftjam.example_manipulator()
    _args.check_branch(parser, model, 2, "--jam")
    for bad in (3, -1):
        with pytest.raises(_Refused) as exc:
            _args.check_branch(parser, model, bad, "--jam")
        assert str(exc.value) == f"argument --jam: {bad} is not a branch of paper-3rrrs (0 to 2)"


def test_check_instants_wants_two(parser):
    _args.check_instants(parser, 2)
    with pytest.raises(_Refused, match="argument --instants: a path needs at least 2 instants"):
        _args.check_instants(parser, 1)


def test_backup_locations_are_by_name_in_the_model_order():
    model = ftjam.example_manipulator()
    locations = _args.backup_locations(model)
    assert list(locations) == [loc.name for loc in model.backup_locations]
    assert locations["A"] is model.backup_locations[0]


def test_read_poses_file_names_the_option(parser, tmp_path):
    good = tmp_path / "poses.csv"
    good.write_text("0,0,0,0,0,0.416\n1,0,0,0,0,0.416\n")
    assert _args.read_poses_file(parser, str(good), "--path").shape == (2, 6)
    with pytest.raises(_Refused, match="argument --poses-file: poses file .* does not exist"):
        _args.read_poses_file(parser, str(tmp_path / "missing.csv"), "--poses-file")


def test_first_unreachable_gives_the_pose_and_the_reason():
    model = ftjam.example_manipulator()
    poses = np.array([[0, 0, 0, 0, 0, 0.416], [0, 0, 0, 0, 0, 2.0]], dtype=float)
    assert _args.first_unreachable(model, poses[:1]) is None
    bad, reason = _args.first_unreachable(model, poses)
    assert bad == 1 and isinstance(reason, str) and reason


def test_print_json_and_write_json(capsys, tmp_path):
    assert _args.print_json({"a": [1, 2]}) == 0
    assert json.loads(capsys.readouterr().out) == {"a": [1, 2]}
    _args.print_json({"a": 1}, indent=None)
    assert capsys.readouterr().out == '{"a": 1}\n'
    out = tmp_path / "doc.json"
    _args.write_json(str(out), {"b": 2}, indent=1)
    assert out.read_text() == '{\n "b": 2\n}\n'


def test_refused_reports_on_stderr_and_returns_2(capsys):
    assert _args.refused("study", ValueError("no pose is reachable")) == 2
    captured = capsys.readouterr()
    # the program's name as it was invoked: python -m ftjam here (the console script: ftjam)
    assert captured.err == "python -m ftjam study: error: no pose is reachable\n"
    assert not captured.out


# -- links --------------------------------------------------------------------------------------

GOUGH = ftjam.builtin_manipulator("gough-stewart")


def test_links_are_labelled_by_index_and_name():
    model = ftjam.example_manipulator()
    labels = [_args.link_label(model, k) for k in range(7)]
    assert labels == ["0 (base)", "1 (link1)", "2", "3 (forearm)", "4", "5", "6 (platform)"]
    assert [_args.link_label(GOUGH, k) for k in (0, 2, 6)] == ["0 (base)", "2", "6 (platform)"]
    # the library's message counts links, not joints, and says how they are counted
    with pytest.raises(
        ValueError,
        match=r"link = 7 is out of range for 7 links \(valid: 0..6\) "
        r"\(link 0 is the base, k the link between the one-DOF joints k - 1 and k",
    ):
        GOUGH.link_index(7)
    with pytest.raises(ValueError, match=r"the named links are \('base', 'link1', 'forearm'\)"):
        model.link_index("elbow")
    # every named link frame is labelled with the index the model gives it
    for name, (k, _, _) in model.link_frames.items():
        assert name in _args.link_label(model, k) and model.link_index(name) == k


def test_a_link_lies_between_the_joints_that_count_it():
    # the Gough-Stewart's U is one-DOF joints 0 and 1, its P joint 2, its S joints 3-5
    assert [_args.joint_part(GOUGH, 0, j) for j in range(6)] == [
        "U, axis 0", "U, axis 1", "P", "S, axis 0", "S, axis 1", "S, axis 2"
    ]  # fmt: skip
    between = [_args.link_between(GOUGH, 0, k) for k in range(7)]
    assert between == [
        "the base",
        "inside the U joint, between its axes 0 and 1",
        "between joint 1 (U, axis 1) and joint 2 (P)",
        "between joint 2 (P) and joint 3 (S, axis 0)",
        "inside the S joint, between its axes 0 and 1",
        "inside the S joint, between its axes 1 and 2",
        "the platform",
    ]
    # the links with a region to search are those with an extent
    assert _args.region_links(GOUGH, range(6)) == [0, 2, 3, 6]
    assert _args.region_links(ftjam.example_manipulator(), [0]) == [0, 1, 3, 6]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        # a link index out of range is a link, not a joint, and the links are listed
        ("7", "'7' is not a link of gough-stewart; its links are 0 (base), 1, 2, 3, 4, 5, "
         "6 (platform) (0 the base, k the link between joints k - 1 and k, 6 the platform); "
         "the links with a region on every studied branch are 0 (base), 2, 3, 6 (platform)"),
        ("forearm", "'forearm' is not a link of gough-stewart"),
        # a link without a region says why and offers the links that have one
        ("1", "link 1 of branch 0 of gough-stewart, inside the U joint, between its axes 0 and "
         "1, has no region to search"),
    ],
)  # fmt: skip
def test_search_link_refuses_a_link_and_lists_the_valid_ones(parser, text, message):
    with pytest.raises(_Refused) as exc:
        _args.search_link(parser, GOUGH, text)
    assert str(exc.value).startswith("argument --search-location: ")
    assert message in str(exc.value)
    assert "0 (base), 2, 3, 6 (platform)" in str(exc.value)


def test_search_link_takes_an_index_or_a_name(parser):
    assert _args.search_link(parser, GOUGH, "2") == 2
    assert _args.search_link(parser, ftjam.example_manipulator(), "forearm") == "forearm"


# -- poses a model cannot reach -----------------------------------------------------------------


def _poses_file(tmp_path):
    path = tmp_path / "poses.csv"
    path.write_text("# two good poses and a pose too high\n0,0,0,0,0,0.416\n0,0,0,0,0,2.0\n"
                    "\n1,0,0,0,0,0.416\n")  # fmt: skip
    return path


def test_an_unreachable_pose_names_its_line_and_branches_and_the_way_out(parser, tmp_path):
    model = ftjam.example_manipulator()
    with pytest.raises(_Refused) as exc:
        _args.read_reachable_poses(parser, model, str(_poses_file(tmp_path)), "--poses-file")
    message = str(exc.value)
    assert message.startswith("argument --poses-file: poses.csv, line 3 (pose 1, counting from 0)")
    assert "cannot be studied: branches 0, 1, 2 unreachable" in message
    assert message.endswith("1 of the file's 3 poses cannot (line 3); --skip-unreachable studies "
                            "the others")  # fmt: skip


def test_skip_unreachable_studies_the_others_and_lists_the_skipped(parser, tmp_path, capsys):
    model = ftjam.example_manipulator()
    path = str(_poses_file(tmp_path))
    poses, skipped = _args.read_reachable_poses(parser, model, path, "--poses-file", skip=True)
    np.testing.assert_array_equal(poses, [[0, 0, 0, 0, 0, 0.416], [1, 0, 0, 0, 0, 0.416]])
    assert [(s["line"], s["index"]) for s in skipped] == [(3, 1)]
    err = capsys.readouterr().err
    assert "skipped 1 of the 3 poses of poses.csv that paper-3rrrs cannot reach (line 3)" in err
    assert "line 3: branches 0, 1, 2 unreachable" in err
    # the first poses only (--poses), and the memory check sees their number before any solve
    seen = []
    poses, skipped = _args.read_reachable_poses(
        parser, model, path, "--poses-file", skip=True, count=1, check=seen.append
    )
    assert poses.shape == (1, 6) and skipped == [] and seen == [1]
    with pytest.raises(_Refused, match="argument --poses: 4 asks for more poses"):
        _args.read_reachable_poses(parser, model, path, "--poses-file", count=4)
