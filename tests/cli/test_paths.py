"""Argument checks shared by the commands: positive numbers, output folders."""

import argparse

import pytest

from robopose.cli.paths import positive, require_folder
from robopose.errors import ConfigError


def test_positive_accepts_finite_numbers_above_zero():
    parse = positive("Hz")
    assert parse("100") == 100.0 and parse("0.5") == 0.5
    for bad in ("0", "-1", "nan", "inf", "fast"):
        with pytest.raises(argparse.ArgumentTypeError, match=f"positive number of Hz, got '{bad}'"):
            parse(bad)


def test_require_folder_names_the_missing_folder(tmp_path):
    assert require_folder(tmp_path / "a.csv", "--out") == tmp_path / "a.csv"
    with pytest.raises(ConfigError, match=r"--out .*: no such directory"):
        require_folder(tmp_path / "no" / "a.csv", "--out")
