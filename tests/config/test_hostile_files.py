"""Malformed and hostile files: each is refused with a located ConfigError, quickly and in
bounded memory, in process and through ``robopose check`` (exit 2, one line, no traceback).

The in-process runs are watched by tracemalloc and an interval timer (a read that blocks, on
a FIFO say, fails the test instead of hanging it); the command-line runs happen in one child
process whose address space is capped at 1 GiB and which is killed after a timeout, so a
regression fails instead of eating the machine.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from robopose.config import load_arm
from robopose.config.animation_file import load_animation
from robopose.errors import ConfigError
from tests.helpers import ROOT

ARM = """\
version: 1
joints:
  - {name: a, axis: [0, 0, 1], limits: [-1, 1]}
  - {name: b, parent: a, axis: [0, 1, 0], xyz: [0, 0, 0.1], limits: [-2, 2]}
  - {name: s, parent: b, type: prismatic, axis: [1, 0, 0], limits: [0, 0.05]}
effectors:
  - {name: tip, joint: s, point: [0.1, 0, 0]}
servos:
  a: {id: 1, model: XL430-W250}
  b: {id: 2, model: XL430-W250}
"""

ANIMATION = """\
version: 1
arm: arm.yaml
keyframes:
  - {time: 0.0, pose: {a: 0.0, b: 0.0}}
  - {time: 1.0, pose: {a: 0.5, b: 0.2}}
"""


def _urdf(body: str, links: str = '<link name="base"/><link name="l1"/>') -> str:
    return f'<?xml version="1.0"?>\n<robot name="r">\n{links}\n{body}\n</robot>\n'


REVOLUTE = ('<joint name="j" type="revolute"><parent link="base"/><child link="l1"/>'
            '<origin xyz="{xyz}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>')


def _joint(name: str, parent: str, child: str, kind: str = "revolute", xyz: str = "0 0 0") -> str:
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>\n')


def _chain(n: int) -> str:
    links = "".join(f'<link name="l{i}"/>' for i in range(n + 1))
    joints = "\n".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        f'<origin xyz="0 0 0.01"/><axis xyz="0 1 0"/><limit lower="-1" upper="1"/></joint>'
        for i in range(n))
    return f'<robot name="chain">{links}\n{joints}</robot>\n'


def _alias_bomb() -> str:
    lines = ["a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, 10):
        prev, name = chr(96 + i), chr(97 + i)
        lines.append(f"{name}: &{name} [{', '.join([f'*{prev}'] * 9)}]")
    return "\n".join(lines) + "\n"


ENTITY_BOMB = """<?xml version="1.0"?>
<!DOCTYPE robot [
  <!ENTITY a "aaaaaaaaaa">
  <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
  <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
  <!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
]>
<robot name="&d;"><link name="base"/></robot>
"""

EXTERNAL_ENTITY = """<?xml version="1.0"?>
<!DOCTYPE robot [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<robot name="&secret;"><link name="base"/></robot>
"""


def _mkfifo(path: Path) -> None:
    os.mkfifo(path)


def _sparse(size: int) -> Callable[[Path], None]:
    def make(path: Path) -> None:
        with open(path, "wb") as handle:
            handle.truncate(size)  # 50 MB of zeros that take no disk space
    return make


def _symlink_loop(path: Path) -> None:
    path.symlink_to(path.name + ".other")
    path.with_name(path.name + ".other").symlink_to(path.name)


@dataclass
class Case:
    """Files to write (text, bytes, or a function that makes the path), the argv of
    ``robopose check`` (the arm config, optionally an animation) and the expected message."""

    id: str
    files: dict[str, str | bytes | Callable[[Path], None]]
    argv: tuple[str, ...]
    match: str  # a regex searched in the message
    loads: Callable | None = None  # a large but legal file: what it must load as


def _arm(text: str, match: str, id: str, **files) -> Case:
    return Case(id, {"arm.yaml": text, **files}, ("arm.yaml",), match)


def _anim(text: str, match: str, id: str) -> Case:
    return Case(id, {"arm.yaml": ARM, "anim.yaml": text}, ("arm.yaml", "anim.yaml"), match)


CASES = [
    _arm(_alias_bomb(), r"arm\.yaml:\d+: YAML: more than 250,000 values", "alias bomb"),
    _arm("version: 1\njoints: &j [*j]\n", r"arm\.yaml:2: YAML: alias \*j is used inside its own",
         "recursive alias"),
    _arm("version: 1\njoints: &j\n  - name: a\n    more: *j\n", r"arm\.yaml:4: YAML: alias \*j",
         "recursive alias in block style"),
    _arm("version: 1\njoints: " + "[" * 20000 + "]" * 20000 + "\n", r"arm\.yaml:2: YAML",
         "20,000 nested brackets"),
    _arm("version: 1\njoints: " + "{a: " * 20000 + "1" + "}" * 20000 + "\n",
         r"arm\.yaml:2: YAML: nested more than 64 levels", "20,000 nested mappings"),
    _arm("version: 1\n" + "".join(f"{' ' * (2 * i)}k{i}:\n" for i in range(200)) + "\n",
         r"arm\.yaml:\d+: YAML: nested more than 64 levels", "deep block nesting"),
    Case("50 MB config", {"arm.yaml": _sparse(50_000_000)}, ("arm.yaml",),
         r"arm\.yaml: file too large: 50,000,000 bytes; at most 8 MiB"),
    Case("FIFO as config", {"arm.yaml": _mkfifo}, ("arm.yaml",),
         r"arm\.yaml: cannot read: a FIFO \(named pipe\), not a regular file"),
    Case("FIFO given as a .urdf", {"r.urdf": _mkfifo}, ("r.urdf",),
         r"r\.urdf: cannot read: a FIFO \(named pipe\), not a regular file"),
    Case("/dev/zero given as the config", {}, ("/dev/zero",),
         r"^(robopose check: )?/dev/zero: cannot read: a character device"),
    Case("directory as config", {"arm.yaml": lambda p: p.mkdir()}, ("arm.yaml",),
         r"arm\.yaml: cannot read: a directory"),
    Case("symlink loop as config", {"arm.yaml": _symlink_loop}, ("arm.yaml",),
         r"arm\.yaml: cannot read: Too many levels of symbolic links"),
    _arm("version: 1\nurdf: /dev/zero\n",
         r"arm\.yaml:2: urdf: /dev/zero: cannot read: a character device", "/dev/zero as urdf"),
    _arm("version: 1\nurdf: pipe.urdf\n", r"arm\.yaml:2: urdf: .*pipe\.urdf: cannot read: a FIFO",
         "FIFO as urdf", **{"pipe.urdf": _mkfifo}),
    _arm("version: 1\nurdf: .\n", r"arm\.yaml:2: urdf: .*: cannot read: a directory",
         "directory as urdf"),
    Case("nameless link", {"r.urdf": _urdf(REVOLUTE.format(xyz="0 0 0"), '<link name="base"/><link/>')},
         ("r.urdf",), r"r\.urdf:3: link: a <link> needs a name"),
    Case("parent without link",
         {"r.urdf": _urdf(REVOLUTE.format(xyz="0 0 0").replace('<parent link="base"/>', "<parent/>"))},
         ("r.urdf",), r"r\.urdf:4: joint 'j': <parent> needs a link"),
    Case("joint without name",
         {"r.urdf": _urdf(REVOLUTE.format(xyz="0 0 0").replace(' name="j"', ""))},
         ("r.urdf",), r"r\.urdf:4: joint: a <joint> needs a name"),
    Case("joint without type",
         {"r.urdf": _urdf(REVOLUTE.format(xyz="0 0 0").replace(' type="revolute"', ""))},
         ("r.urdf",), r"r\.urdf:4: joint 'j': unsupported joint type None"),
    Case("child pointing nowhere",
         {"r.urdf": _urdf(REVOLUTE.format(xyz="0 0 0").replace('child link="l1"', 'child link="x"'))},
         ("r.urdf",), r"r\.urdf:4: joint 'j' <child link=\"x\">: unknown link 'x'"),
    Case("joints in a cycle", {"r.urdf": _urdf(
        _joint("j", "base", "l1") + _joint("k", "l2", "l3") + _joint("m", "l3", "l2"),
        '<link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>')},
        ("r.urdf",), r"r\.urdf:5: joint 'k': .*not connected to the root link 'base'"),
    Case("NaN in a URDF origin", {"r.urdf": _urdf(REVOLUTE.format(xyz="nan 0 0"))}, ("r.urdf",),
         r"r\.urdf:4: joint 'j' <origin xyz=\"nan 0 0\">: xyz must be finite numbers"),
    Case("inf under a fixed joint", {"r.urdf": _urdf(
        _joint("mount", "base", "l1", kind="fixed", xyz="0 inf 0") + _joint("j", "l1", "l2"),
        '<link name="base"/><link name="l1"/><link name="l2"/>')},
        ("r.urdf",), r"r\.urdf:4: joint 'mount' <origin xyz=.*>: xyz must be finite numbers"),
    Case("absurd URDF limit",
         {"r.urdf": _urdf(REVOLUTE.format(xyz="0 0 0").replace('upper="1"', 'upper="1e300"'))},
         ("r.urdf",), r"r\.urdf:4: joint 'j' <limit upper=\"1e300\">: upper must be a finite number within"),
    Case("XML entity bomb", {"r.urdf": ENTITY_BOMB}, ("r.urdf",),
         r"r\.urdf:2: XML: document type declarations .* are not accepted"),
    Case("external XML entity", {"r.urdf": EXTERNAL_ENTITY}, ("r.urdf",),
         r"r\.urdf:2: XML: document type declarations"),
    Case("deeply nested XML", {"r.urdf": "<robot>" + "<a>" * 20000 + "</a>" * 20000 + "</robot>"},
         ("r.urdf",), r"r\.urdf:1: XML: elements nested more than 64"),
    Case("URDF that is no XML", {"r.urdf": b"\x89PNG\r\n\x1a\n" + bytes(range(256))}, ("r.urdf",),
         r"r\.urdf:\d+: (XML|not UTF-8)"),
    _arm(ARM.replace("limits: [0, 0.05]", "limits: [0, .inf]"),
         r"arm\.yaml:5: joints\[2\]\.limits\[1\]: expected a finite number", "inf prismatic limit"),
    _arm(ARM.replace("model: XL430-W250}", "model: XL430-W250, limits: [-.inf, 1]}", 1),
         r"arm\.yaml:9: servos\.a\.limits\[0\]: expected a finite number", "inf servo limit"),
    _arm(ARM.replace("xyz: [0, 0, 0.1]", "xyz: [0, 0, .nan]"),
         r"arm\.yaml:4: joints\[1\]\.xyz\[2\]: expected a finite number", "NaN origin in YAML"),
    _arm(ARM.replace("axis: [0, 1, 0]", "axis: [1.0e+200, 0, 0]"),
         r"arm\.yaml:4: joints\[1\]\.axis\[0\]: .*within ±1e\+06", "absurd axis"),
    _arm(ARM.replace("limits: [-2, 2]", "limits: [-2, 1.0e+300]"),
         r"arm\.yaml:4: joints\[1\]\.limits\[1\]: .*within ±1e\+06", "absurd limit"),
    _arm(ARM.replace("b: {id: 2, model: XL430-W250}",
                     "b: {id: 2, model: XL430-W250, max_velocity: 1.0e+308}"),
         r"arm\.yaml:10: servos\.b\.max_velocity: .*within ±10000", "absurd velocity cap"),
    _arm(ARM + "bus: {baudrate: 4500000}\n",
         r"arm\.yaml:11: bus\.baudrate: baudrate 4500000 is not a rate dynamixel-sdk can set; "
         r"choose one of 9600, 57600", "baud rate the SDK cannot set"),
    _arm(ARM + "poses:\n  home: {a: .nan}\n", r"arm\.yaml:12: poses\.home\.a: expected a finite number",
         "NaN in a named pose"),
    _arm(ARM + "poses:\n  home: {a: 1.0e+308}\n", r"arm\.yaml:12: poses\.home\.a: .*within ±1e\+06",
         "1e308 in a named pose"),
    _arm(ARM.replace("id: 1", "id: 0x" + "f" * 5000),
         r"arm\.yaml:9: servos\.a\.id: expected an integer in 0\.\.252, got an integer of 20000 bits",
         "huge hex integer"),
    _arm(ARM.replace("version: 1", "version: 0x" + "f" * 5000),
         r"arm\.yaml:1: version: expected an integer in 0\.\.1000, got an integer of 20000 bits",
         "huge hex version"),
    _arm(ARM + "bus: {baudrate: 0x" + "f" * 5000 + "}\n",
         r"arm\.yaml:11: bus\.baudrate: expected an integer in 1\.\.100000000", "huge hex baud rate"),
    _anim(ANIMATION.replace("version: 1", "version: 0x" + "f" * 5000),
          r"anim\.yaml:1: version: expected an integer in 0\.\.1000", "huge hex animation version"),
    _arm(ARM.replace("id: 1", "id: " + "9" * 5000), r"arm\.yaml:9: YAML: cannot read '9999",
         "5,000-digit integer"),
    _arm(ARM + "? " + "n" * 2_000_000 + "\n: 1\n", r"arm\.yaml:11: .*unknown key 'nnnn.*characters\)$",
         "2 MB unknown key"),
    _arm(b"\x00\xff\xfe garbage \x80\x81" + bytes(range(256)),
         r"arm\.yaml:1: not UTF-8 text", "binary garbage"),
    _arm(ARM.encode() + b"# caf\xe9\n", r"arm\.yaml:11: not UTF-8 text: byte 0xe9", "latin-1 byte"),
    _arm(ARM + "name: a\x00b\n", r"arm\.yaml:11: YAML: .*control characters|arm\.yaml:11: YAML",
         "NUL byte"),
    _arm("", r"arm\.yaml:1: expected a mapping, got nothing", "empty file"),
    _arm("- version: 1\n", r"arm\.yaml:1: expected a mapping, got a list", "a list"),
    _arm("just words\n", r"arm\.yaml:1: expected a mapping, got 'just words'", "a scalar"),
    _arm(ARM + "---\nversion: 1\n", r"arm\.yaml:11: YAML syntax: but found another document",
         "two documents"),
    _arm("version: 1\njoints: !!python/object/apply:os.system [echo hi]\n",
         r"arm\.yaml:2: joints: YAML: the tag 'tag:yaml.org,2002:python/object/apply:os.system' is "
         r"not accepted here", "python tag on a list"),
    _arm("version: !!python/name:os.system 1\n",
         r"arm\.yaml:1: YAML syntax: could not determine a constructor", "python tag on a scalar"),
    _arm("version: 1\njoints: [\n", r"arm\.yaml:3: YAML syntax", "truncated file"),
    _anim(ANIMATION.replace("time: 1.0", "time: 1.0e+308"),
          r"anim\.yaml:5: keyframes\[1\]\.time: expected a number ≤ 1e\+07", "key time 1e308"),
    _anim(ANIMATION.replace("time: 1.0", "time: 1.0e+9"),
          r"anim\.yaml:5: keyframes\[1\]\.time: expected a number ≤ 1e\+07", "key time 1e9"),
    _anim(ANIMATION.replace("time: 1.0", "time: .nan"),
          r"anim\.yaml:5: keyframes\[1\]\.time: expected a finite number", "key time NaN"),
    _anim(ANIMATION.replace("a: 0.5", "a: 1.0e+308"),
          r"anim\.yaml:5: keyframes\[1\]\.pose\.a: .*within ±1e\+06", "key value 1e308"),
    _anim(ANIMATION.replace("a: 0.5", "a: -.inf"),
          r"anim\.yaml:5: keyframes\[1\]\.pose\.a: expected a finite number", "key value -inf"),
    _anim(ANIMATION.replace("pose: {a: 0.5", "hold: 86000, pose: {a: 0.5")
          .replace("time: 0.0,", "time: 0.0, hold: 1.0e+300,"),
          r"anim\.yaml:4: keyframes\[0\]\.hold: expected a number ≤ 1e\+07", "absurd hold"),
    _anim(ANIMATION + "loop: 1000000000000\n",
          r"anim\.yaml:6: loop: expected an integer in 1\.\.1000000", "absurd loop count"),
    _anim(_alias_bomb(), r"anim\.yaml:\d+: YAML: more than 250,000 values", "alias bomb animation"),
    Case("1,500-joint URDF chain", {"chain.urdf": _chain(1500)}, ("chain.urdf",), "",
         loads=lambda arm: len(arm.tree) == 1500),
    Case("1,500-joint YAML chain", {"arm.yaml": "version: 1\njoints:\n" + "".join(
        f"  - {{name: j{i}{f', parent: j{i - 1}' if i else ''}, axis: [0, 1, 0], "
        f"xyz: [0, 0, 0.01], limits: [-1, 1]}}\n" for i in range(1500))
        + "effectors:\n  - {name: tip, joint: j1499}\n"}, ("arm.yaml",), "",
        loads=lambda arm: len(arm.tree) == 1500),
    Case("2,000 key frames", {"arm.yaml": ARM, "anim.yaml": ANIMATION.split("keyframes:")[0]
                              + "keyframes:\n" + "".join(
        f"  - {{time: {i * 0.1:.1f}, pose: {{a: {(i % 7) / 100}, b: 0.1, s: 0.01}}}}\n"
        for i in range(2000))}, ("arm.yaml", "anim.yaml"), "",
        loads=lambda animation: len(animation.timeline.keys) == 2000),
]
IDS = [c.id for c in CASES]
assert len(set(IDS)) == len(IDS)


def _make(case: Case, folder: Path) -> list[str]:
    """Write the case's files into ``folder``; the argv with full paths."""
    for name, content in case.files.items():
        path = folder / name
        if callable(content):
            content(path)
        elif isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
    if "arm.yaml" not in case.files and any(a == "arm.yaml" for a in case.argv):
        (folder / "arm.yaml").write_text(ARM)
    return [str(folder / a) for a in case.argv]  # an absolute argument stays as it is


class _Timeout(Exception):
    pass


@pytest.fixture
def alarm():
    """Fail, instead of hanging, when a load blocks (on a FIFO, say) for 20 s."""
    def ring(signum, frame):
        raise _Timeout("the load blocked")
    old = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, 20.0)
    yield
    signal.setitimer(signal.ITIMER_REAL, 0.0)
    signal.signal(signal.SIGALRM, old)


def _load(argv: list[str]):
    """The arm, or the animation when there is one, loaded as ``robopose check`` loads them."""
    arm = load_arm(argv[0])
    return load_animation(argv[1], arm) if len(argv) > 1 else arm


MEMORY_BOUND = 64 * 2**20  # [bytes] traced by tracemalloc for one case (the largest: ~15)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_refused_in_process_with_a_located_error_and_bounded_memory(case, tmp_path, alarm):
    argv = _make(case, tmp_path)
    tracemalloc.start()
    try:
        if case.loads:
            loaded = _load(argv)
        else:
            with pytest.raises(ConfigError) as info:
                _load(argv)
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert peak < MEMORY_BOUND, f"{case.id}: {peak / 2**20:.0f} MiB"
    if case.loads:
        assert case.loads(loaded), case.id
    else:
        message = str(info.value)
        assert "\n" not in message
        assert info.value.file is not None
        assert re.search(case.match, message), message


# One child process runs every case through the command line: address space capped, killed
# after a timeout, each case's exit status and stderr recorded.
_RUNNER = textwrap.dedent("""
    import contextlib, io, json, resource, sys, traceback
    resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
    from robopose.cli.main import main
    out = {}
    for name, argv in json.loads(sys.argv[1]).items():
        err = io.StringIO()
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                code = main(["check", *argv])
        except BaseException:
            code, err = "raised", io.StringIO(traceback.format_exc())
        out[name] = [code, err.getvalue()]
    print(json.dumps(out))
""")


@pytest.fixture(scope="module")
def cli_results(tmp_path_factory):
    runs = {}
    for i, case in enumerate(CASES):
        folder = tmp_path_factory.mktemp(f"case{i}")
        runs[case.id] = _make(case, folder)
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    done = subprocess.run([sys.executable, "-c", _RUNNER, json.dumps(runs)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.splitlines()[-1])


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_refused_by_check_with_exit_2_and_one_line(case, cli_results):
    code, stderr = cli_results[case.id]
    if case.loads:
        assert code == 0, stderr
        return
    assert code == 2, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in stderr, stderr
    assert lines[0].startswith("robopose check: ")
    assert re.search(case.match, lines[0]), lines[0]


@pytest.mark.parametrize(("arm", "match"), [
    ("/dev/zero", r"^/dev/zero: cannot read: a character device"),
    ("pipe.yaml", r"pipe\.yaml: cannot read: a FIFO"),
    ("folder", r"anim\.yaml:2: arm: .*folder: cannot read: a directory|folder: cannot read: a directory"),
])
def test_an_animation_naming_a_device_fifo_or_folder_as_its_arm_is_refused(arm, match, tmp_path, alarm):
    os.mkfifo(tmp_path / "pipe.yaml")
    (tmp_path / "folder").mkdir()
    (tmp_path / "anim.yaml").write_text(ANIMATION.replace("arm: arm.yaml", f"arm: {arm}"))
    with pytest.raises(ConfigError, match=match):
        load_animation(tmp_path / "anim.yaml")


def test_trajectory_files_are_read_the_same_bounded_way(tmp_path, alarm):
    from robopose.config.export import read_csv, read_json

    os.mkfifo(tmp_path / "pipe.csv")
    with pytest.raises(ConfigError, match=r"pipe\.csv: cannot read: a FIFO"):
        read_csv(tmp_path / "pipe.csv")
    with pytest.raises(ConfigError, match=r"zero\.json: cannot read: a character device"):
        (tmp_path / "zero.json").symlink_to("/dev/zero")
        read_json(tmp_path / "zero.json")
    (tmp_path / "deep.json").write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(ConfigError, match=r"deep\.json: JSON: nested too deeply"):
        read_json(tmp_path / "deep.json")
    with open(tmp_path / "huge.csv", "wb") as handle:
        handle.truncate(50_000_000)
    with pytest.raises(ConfigError, match=r"huge\.csv: file too large"):
        read_csv(tmp_path / "huge.csv")


_WITHOUT_LIBYAML = textwrap.dedent("""
    import json, sys
    sys.modules["yaml.cyaml"] = sys.modules["yaml._yaml"] = None  # as if built without libyaml
    import yaml
    assert not yaml.__with_libyaml__
    from robopose.config import parse_arm
    from robopose.config.source import Document
    from robopose.errors import ConfigError
    out = []
    for text in json.loads(sys.argv[1]):
        try:
            parse_arm(Document(text, "arm.yaml"))
            out.append("loaded")
        except ConfigError as exc:
            out.append(str(exc))
    print(json.dumps(out))
""")


def test_the_same_yaml_refusals_without_libyaml():
    cases = [c for c in CASES if set(c.files) == {"arm.yaml"} and isinstance(c.files["arm.yaml"], str)
             and c.loads is None and "urdf" not in c.files["arm.yaml"]
             and len(c.files["arm.yaml"]) < 100_000]
    texts = [c.files["arm.yaml"] for c in cases]
    done = subprocess.run([sys.executable, "-c", _WITHOUT_LIBYAML, json.dumps(texts)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    messages = json.loads(done.stdout)
    assert len(cases) > 20
    for case, message in zip(cases, messages):
        if "YAML syntax" in case.match:  # the pure-Python parser words some syntax errors its own way
            assert re.search(r"^arm\.yaml:\d+: YAML", message), (case.id, message)
        else:
            assert re.search(case.match, message), (case.id, message)
