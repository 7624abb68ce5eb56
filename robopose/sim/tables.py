"""Control tables of the simulated servos.

For Protocol 2.0 models the addresses and sizes come, at run time, from the control-table
``.model`` files that dynamixel-sdk ships in ``dynamixel_easy_sdk/control_table`` (located with
importlib, never imported). Those files hold only address, size and name; what they lack
(initial value, access, range, EEPROM or RAM) is kept as data in :mod:`robopose.sim.table_data`.
The AX-12A (Protocol 1.0) is not in the SDK files, so its whole table is data.
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass
from enum import Enum
from functools import cache
from pathlib import Path

from robopose.errors import UnknownNameError
from robopose.model.servo_models import ServoModel, servo_model
from robopose.sim import table_data


class Access(Enum):
    """Who may change an item: the host (``RW``) or only the servo itself (``R``)."""

    R = "R"
    RW = "RW"


@dataclass(frozen=True)
class Item:
    """One control-table item: ``size`` bytes at ``address``, little endian."""

    name: str
    address: int
    size: int
    access: Access
    initial: int
    low: int
    high: int
    signed: bool
    eeprom: bool
    choices: tuple[int, ...] = ()  # when not empty, the only values a write may carry

    @property
    def end(self) -> int:
        return self.address + self.size

    def accepts(self, value: int) -> bool:
        if self.choices:
            return value in self.choices
        return self.low <= value <= self.high

    def decode(self, raw: bytes) -> int:
        return int.from_bytes(raw, "little", signed=self.signed)

    def encode(self, value: int) -> bytes:
        return (value & ((1 << (8 * self.size)) - 1)).to_bytes(self.size, "little")


@dataclass(frozen=True)
class ControlTable:
    """All items of one model, plus the size of its register image [bytes]."""

    model: ServoModel
    items: tuple[Item, ...]
    size: int

    def __post_init__(self) -> None:
        by_name = {item.name: item for item in self.items}
        at: dict[int, Item] = {}
        for item in self.items:
            for address in range(item.address, item.end):
                at[address] = item
        object.__setattr__(self, "_by_name", by_name)
        object.__setattr__(self, "_at", at)

    def __getitem__(self, name: str) -> Item:
        try:
            return self._by_name[name]  # type: ignore[attr-defined]
        except KeyError:
            raise UnknownNameError(f"{self.model.name} control item", name, self._by_name) from None  # type: ignore[attr-defined]

    def __contains__(self, name: str) -> bool:
        return name in self._by_name  # type: ignore[attr-defined]

    def item_at(self, address: int) -> Item | None:
        """The item covering byte ``address``, or ``None`` for an unused address."""
        return self._at.get(address)  # type: ignore[attr-defined]

    def items_in(self, address: int, length: int) -> list[Item]:
        """The items that bytes ``address .. address+length-1`` touch, in address order."""
        found: list[Item] = []
        for a in range(address, address + length):
            item = self._at.get(a)  # type: ignore[attr-defined]
            if item is not None and (not found or found[-1] is not item):
                found.append(item)
        return found

    def initial_image(self) -> bytearray:
        image = bytearray(self.size)
        for item in self.items:
            image[item.address : item.end] = item.encode(item.initial)
        return image


def sdk_table_dir() -> Path:
    """The directory of dynamixel-sdk's ``.model`` files."""
    spec = importlib.util.find_spec("dynamixel_easy_sdk")
    if spec is None or not spec.submodule_search_locations:
        raise FileNotFoundError("dynamixel-sdk's dynamixel_easy_sdk package is not installed")
    return Path(next(iter(spec.submodule_search_locations))) / "control_table"


@cache
def sdk_model_file(number: int) -> Path:
    """The ``.model`` file that the SDK's index ``dynamixel.model`` names for model ``number``."""
    directory = sdk_table_dir()
    for line in (directory / "dynamixel.model").read_text(encoding="utf-8").splitlines():
        fields = line.split("\t")
        if len(fields) >= 2 and fields[0].strip().isdigit() and int(fields[0]) == number:
            return directory / fields[1].strip()
    raise FileNotFoundError(f"model number {number} is not listed in {directory / 'dynamixel.model'}")


def read_sdk_rows(path: Path) -> list[tuple[int, int, str]]:
    """``(address, size, name)`` rows of a ``.model`` file's ``[control table]`` section."""
    rows: list[tuple[int, int, str]] = []
    section = ""
    for line in path.read_text(encoding="utf-8").splitlines():
        text = line.strip()
        if text.startswith("["):
            section = text
            continue
        fields = [f.strip() for f in line.split("\t")]
        if section == "[control table]" and len(fields) >= 3 and fields[0].isdigit():
            rows.append((int(fields[0]), int(fields[1]), fields[2]))
    return rows


def _item(name: str, address: int, size: int, spec: table_data.Spec, eeprom_end: int) -> Item:
    signed = spec.signed
    full_low = -(1 << (8 * size - 1)) if signed else 0
    full_high = (1 << (8 * size - 1)) - 1 if signed else (1 << (8 * size)) - 1
    low = full_low if spec.low is None else spec.low
    high = full_high if spec.high is None else spec.high
    return Item(
        name, address, size, spec.access_enum(Access), spec.initial, low, high, signed,
        address < eeprom_end, spec.choices,
    )


def _indirect_items(rows: list[tuple[int, int, str]], data: table_data.ModelData) -> list[Item]:
    """Indirect Address k (2 bytes, initially pointing at Indirect Data k) and Indirect Data k
    (1 byte) for every bank; the SDK files list only each bank's first pair."""
    where = {name: address for address, _, name in rows}
    top = max(max(a + size for a, size, _ in rows),
              max(where[d] + n for _, d, n in data.indirect) if data.indirect else 0) - 1
    items: list[Item] = []
    number = 1
    for address_name, data_name, count in data.indirect:
        first_address, first_data = where[address_name], where[data_name]
        for k in range(count):
            data_at = first_data + k
            items.append(Item(f"Indirect Address {number}", first_address + 2 * k, 2, Access.RW,
                              data_at, 64, top, False, False))
            items.append(Item(f"Indirect Data {number}", data_at, 1, Access.RW, 0, 0, 255,
                              False, False))
            number += 1
    return items


@cache
def control_table(model_name: str) -> ControlTable:
    """The control table of ``model_name`` (e.g. ``"XL430-W250"``)."""
    model = servo_model(model_name)
    data = table_data.MODELS.get(model.name)
    if data is None:
        raise UnknownNameError("simulated servo model", model_name, table_data.MODELS)
    items: list[Item] = []
    if model.protocol == 2:
        rows = read_sdk_rows(sdk_model_file(model.number))
        indirect = _indirect_items(rows, data)
        seen: set[int] = {a for item in indirect for a in range(item.address, item.end)}
        items.extend(indirect)
        for address, size, name in rows:
            if address in seen:  # aliases such as "Indirect Address Write" share an address
                continue
            seen.add(address)
            spec = data.specs.get(name, table_data.UNLISTED)
            items.append(_item(name, address, size, spec, data.eeprom_end))
    else:
        for name, (address, size) in data.layout.items():
            items.append(_item(name, address, size, data.specs[name], data.eeprom_end))
    items.sort(key=lambda i: i.address)
    size = max(item.end for item in items)
    return ControlTable(model, tuple(items), size)
