"""The ``robopose`` entry point: exit codes and how failures outside the commands are reported."""

import subprocess
import sys

import pytest

import robopose.cli.export as export_command
from robopose.cli.main import EXIT_BAD_INPUT, EXIT_FAILED, main
from tests.helpers import CONFIGS

EXAMPLES = CONFIGS.parent / "examples"


def test_a_closed_pipe_ends_quietly_without_a_traceback():
    command = [sys.executable, "-m", "robopose", "check", str(CONFIGS / "planar_branching.yaml")]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # the reader is gone before the command writes anything
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == EXIT_FAILED
    assert "Traceback" not in err and "BrokenPipeError" not in err


@pytest.mark.parametrize(("error", "code"), [
    (PermissionError(13, "Permission denied", "/srv/out.csv"), EXIT_BAD_INPUT),
    (FileNotFoundError(2, "No such file or directory", "/srv/missing/out.csv"), EXIT_BAD_INPUT),
    (OSError(5, "Input/output error"), EXIT_FAILED),
])
def test_os_errors_name_the_path_and_exit_without_a_traceback(error, code, monkeypatch, capsys):
    def failing_run(args):
        raise error

    monkeypatch.setattr(export_command, "run", failing_run)
    assert main(["export", "a.yaml", "b.yaml", "--out", "out.csv"]) == code
    err = capsys.readouterr().err
    expected = f"{error.filename}: {error.strerror}" if error.filename else error.strerror
    assert err == f"robopose export: {expected}\n"


def test_rendering_into_a_file_instead_of_a_directory_is_bad_input(tmp_path, capsys):
    taken = tmp_path / "frames"
    taken.write_text("")
    assert main(["render", str(CONFIGS / "openmanipulator_x.yaml"), str(EXAMPLES / "omx_wave.yaml"),
                 "--out", str(taken), "--fps", "1", "--size", "64x48"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.startswith(f"robopose render: {taken}: ") and "Traceback" not in err


def test_an_extra_argument_is_reported_with_the_subcommands_usage(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["check", "arm.yaml", "anim.yaml", "extra.yaml"])
    assert stop.value.code == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.startswith("usage: robopose check ")
    assert "robopose check: error: unrecognized arguments: extra.yaml" in err
