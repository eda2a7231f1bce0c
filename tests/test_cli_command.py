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
