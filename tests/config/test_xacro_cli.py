"""--xacro-arg on the command line: every command that takes a config has it, one place."""

from pathlib import Path

import pytest

from robopose.cli.main import build_parser, main

DATA = Path(__file__).parent.parent / "data" / "xacro"
NEEDS_ARG = DATA / "broken" / "needs_arg.urdf.xacro"


def test_every_command_with_a_config_takes_xacro_args():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    with_config = [name for name, p in sub.choices.items()
                   if any(a.dest == "config" for a in p._actions)]
    assert "check" in with_config and "edit" in with_config and "play" in with_config
    for name in with_config:
        assert any(a.dest == "xacro_args" for a in sub.choices[name]._actions), name
    assert not any(a.dest == "xacro_args" for a in sub.choices["scan"]._actions)


def test_check_passes_xacro_args_to_the_description(capsys):
    assert main(["check", str(NEEDS_ARG), "--xacro-arg", "height:=0.3"]) == 0
    out = capsys.readouterr().out
    assert "needs_arg: 1 joint" in out and out.rstrip().endswith("ok")


def test_a_missing_argument_is_one_line_with_exit_2(capsys):
    assert main(["check", str(NEEDS_ARG)]) == 2
    err = capsys.readouterr().err
    assert err == (f"robopose check: {NEEDS_ARG}:7: xacro: undefined xacro argument 'height': "
                   "give it as --xacro-arg height:=VALUE or under xacro_args: in the config\n")


def test_a_malformed_xacro_arg_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as info:
        main(["check", str(NEEDS_ARG), "--xacro-arg", "height=0.3"])
    assert info.value.code == 2
    assert "expected NAME:=VALUE, got 'height=0.3'" in capsys.readouterr().err
