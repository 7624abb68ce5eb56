"""The text merge on its own, over any data: whatever a file holds and in whatever style it was
written (block, flow, mixed), merging new data into its text gives a file that parses to exactly
the new data (or is refused as a change the text cannot carry, which the writers answer with fresh
text and a backup), and merging the data it already holds changes no byte."""

from __future__ import annotations

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.config.yaml_merge import CannotMerge, merge_text
from robopose.config.yaml_text import YamlText

KEYS = st.sampled_from(["id", "limits", "offset", "registers", "joints", "a", "b", "name"])
PLAIN = st.one_of(st.integers(-1000, 1000), st.floats(-10, 10, allow_nan=False, width=32),
                  st.booleans(), st.sampled_from(["x", "gripper", "two words"]))


def _values(depth: int):
    if depth == 0:
        return PLAIN
    inner = _values(depth - 1)
    return st.one_of(PLAIN, st.lists(inner, min_size=1, max_size=3),
                     st.dictionaries(KEYS, inner, min_size=1, max_size=3))


DATA = st.dictionaries(KEYS, _values(3), min_size=1, max_size=4)


def _changed(data, draw):
    """``data`` with some entries changed, some added (collections too) and some removed."""
    if isinstance(data, dict):
        out = {}
        for key, value in data.items():
            if draw(st.integers(0, 5)) == 0:
                continue  # removed
            out[key] = _changed(value, draw)
        for key in draw(st.lists(KEYS, max_size=2)):
            if key not in out:
                out[key] = draw(_values(2))
        return out or {"id": 1}
    if isinstance(data, list):
        return [_changed(v, draw) for v in data] + draw(st.lists(_values(1), max_size=1))
    return draw(PLAIN) if draw(st.booleans()) else data


@settings(max_examples=300, deadline=None)
@given(DATA, st.sampled_from([False, True, None]), st.data())
def test_the_merged_text_parses_to_the_new_data(data, flow, draw) -> None:
    text = yaml.safe_dump(data, default_flow_style=flow, sort_keys=False, width=1 << 20)
    assert merge_text(YamlText(text, "f.yaml"), data) == text
    new = _changed(data, draw.draw)
    try:
        merged = merge_text(YamlText(text, "f.yaml"), new)
    except CannotMerge:  # the writer then keeps the file as NAME.bak and writes fresh text
        return
    try:
        back = yaml.safe_load(merged)
    except yaml.YAMLError as exc:
        raise AssertionError(f"{text!r} + {new!r} gave {merged!r}: {exc}") from None
    assert back == new, (text, new, merged)
