"""Control tables: addresses from dynamixel-sdk's model files, the rest from e-Manual data."""

import pytest

from robopose.sim.tables import Access, control_table, read_sdk_rows, sdk_model_file


@pytest.mark.parametrize(("model", "number"), [("XL430-W250", 1060), ("XM430-W350", 1020),
                                              ("XL330-M288", 1200)])
def test_every_sdk_row_is_in_the_table_at_its_address(model, number):
    table = control_table(model)
    rows = read_sdk_rows(sdk_model_file(number))
    assert len(rows) > 40
    for address, size, _name in rows:
        item = table.item_at(address)
        assert item is not None and item.address == address and item.size == size


def test_x_series_essentials():
    table = control_table("XL430-W250")
    goal, present, torque = table["Goal Position"], table["Present Position"], table["Torque Enable"]
    assert (goal.address, goal.size, goal.access, goal.signed) == (116, 4, Access.RW, True)
    assert present.access is Access.R and not present.eeprom
    assert table["Max Position Limit"].eeprom and not torque.eeprom
    assert table["Operating Mode"].choices == (1, 3, 4, 16)
    assert "Present Load" in table and "Present Current" not in table
    assert "Present Current" in control_table("XM430-W350")


def test_ax12a_table_is_data():
    table = control_table("AX-12A")
    assert table["Goal Position"].address == 30 and table["Present Position"].address == 36
    assert table["Model Number"].initial == 12
    assert table["CW Angle Limit"].eeprom and not table["Torque Enable"].eeprom


def test_items_in_a_span():
    table = control_table("XM430-W350")
    names = [i.name for i in table.items_in(108, 12)]
    assert names == ["Profile Acceleration", "Profile Velocity", "Goal Position"]
    assert table.item_at(14) is None


def test_unknown_model_lists_known_ones():
    with pytest.raises(KeyError, match="XL430-W250"):
        control_table("MX-28")
