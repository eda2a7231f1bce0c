"""``ftjam.cli._command``: one command's wiring, as a sub-parser or a parser of its own."""

from __future__ import annotations

import argparse

import pytest

import ftjam.cli
from ftjam.cli import _command


def _command_under_test(calls):
    def add_arguments(p):
        p.add_argument("--n", type=int, default=1)

    def run(args, parser):
        calls.append((args, parser))
        return None if args.n == 1 else args.n

    return _command.Command(
        "demo", run, help="a demo command", add_arguments=add_arguments, description="Demo."
    )


def test_register_adds_a_sub_parser_that_runs_the_command():
    calls = []
    command = _command_under_test(calls)
    parser = argparse.ArgumentParser(prog=_command.PROG)
    sub = command.register(parser.add_subparsers(dest="command", required=True))
    assert sub.prog == "python -m ftjam demo" and sub.description == "Demo."
    assert "a demo command" in parser.format_help()
    assert _command.run(parser, ["demo"]) == 0  # None is exit code 0
    assert _command.run(parser, ["demo", "--n", "3"]) == 3
    args, given = calls[-1]
    assert given is sub and args.command == "demo"


def test_main_runs_the_command_alone_with_the_same_usage():
    calls = []
    command = _command_under_test(calls)
    assert command.main(["--n", "4"]) == 4
    args, parser = calls[-1]
    assert parser.prog == "python -m ftjam demo" and args.n == 4
    assert repr(command) == "Command('demo')"


def test_bad_arguments_exit_with_2(capsys):
    command = _command_under_test([])
    with pytest.raises(SystemExit) as exc:
        command.main(["--n", "x"])
    assert exc.value.code == 2
    assert "python -m ftjam demo: error: argument --n" in capsys.readouterr().err


def test_a_command_without_options():
    command = _command.Command("bare", lambda args, parser: 0, help="no options")
    assert command.main([]) == 0
    with pytest.raises(SystemExit):
        command.main(["--n", "1"])


def test_every_command_module_is_wired_by_its_command():
    for module in ftjam.cli.COMMANDS:
        command = module.COMMAND
        assert isinstance(command, _command.Command)
        assert module.register == command.register and module.main == command.main
        assert module.add_arguments is command.add_arguments


@pytest.mark.parametrize(
    ("argv0", "name"),
    [
        ("/home/u/.venv/bin/ftjam", "ftjam"),  # the console script
        ("ftjam", "ftjam"),
        ("C:\\Python\\Scripts\\ftjam.exe", "ftjam"),
        ("/src/ftjam/__main__.py", "python -m ftjam"),  # what Python reports for -m
        ("/home/u/.venv/bin/pytest", "python -m ftjam"),  # ftjam.cli.main in-process
        ("", "python -m ftjam"),
    ],
)
def test_the_program_is_named_as_it_was_invoked(argv0, name, monkeypatch):
    assert _command.program_name(argv0) == name
    monkeypatch.setattr("sys.argv", [argv0, "study"])
    assert _command.program_name() == name
    assert ftjam.cli.build_parser().prog == name


def test_an_error_prints_one_short_usage_line_and_the_message(capsys, monkeypatch):
    monkeypatch.setattr("sys.argv", ["/usr/bin/ftjam", "study"])
    with pytest.raises(SystemExit) as exc:
        ftjam.cli.main(["study", "--poses", "0"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [
        "usage: ftjam study [options]   (ftjam study --help lists them)",
        "ftjam study: error: argument --poses: must be a positive integer, got 0",
    ]
    # the full usage is still what --help prints
    with pytest.raises(SystemExit) as exc:
        ftjam.cli.main(["study", "--help"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.startswith("usage: ftjam study [-h] [--model NAME_OR_FILE]")


def test_a_command_alone_has_the_short_usage_too(capsys):
    command = _command_under_test([])
    with pytest.raises(SystemExit):
        command.main(["--n", "x"])
    assert capsys.readouterr().err.splitlines() == [
        "usage: python -m ftjam demo [options]   (python -m ftjam demo --help lists them)",
        "python -m ftjam demo: error: argument --n: invalid int value: 'x'",
    ]
