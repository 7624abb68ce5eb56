"""``robopose sim`` argument checks (serving the bus is tested in tests/sim/test_cli.py)."""

import pytest

from robopose.cli.main import main
from tests.helpers import CONFIGS


@pytest.mark.parametrize("value", ["-1", "255", "x"])
def test_return_delay_outside_the_register_is_refused(value, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["sim", str(CONFIGS / "planar_3link.yaml"), "--return-delay", value])
    assert stop.value.code == 2
    assert f"expected a whole number 0..254 (2 µs units), got '{value}'" in capsys.readouterr().err
