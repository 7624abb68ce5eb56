"""How fast hostile files are refused, and what the bounded loader costs on legal ones.

Times, as medians over a few repeats: refusing a 50 MB config (the size cap), an alias bomb,
20,000 nested brackets, a FIFO named as ``urdf:``; loading a 1,500-joint URDF chain and its
YAML form; and parsing a large legal document (about 200,000 values) with the bounded loader
(``Document``, which also records every line) against plain ``yaml.safe_load`` (libyaml where
PyYAML has it) in the same run, with the ratio. Then saving into an existing file (the merge
that keeps the user's text) against writing a new one, and, when ruamel.yaml is installed, its
round-trip load time and how many bundled files it gives back byte for byte. Peak memory
(ru_maxrss) is printed at the end.

    python benchmarks/config_bench.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import io
import os
import resource
import shutil
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import yaml

from robopose.config import load_arm, save_arm
from robopose.config.source import Document
from robopose.config.yaml_text import YamlText
from robopose.errors import ConfigError

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time

ROOT = Path(__file__).resolve().parents[1]


def _refused(path: Path):
    def run():
        try:
            load_arm(path)
        except ConfigError:
            return
        raise AssertionError(f"{path} loaded")
    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="config_bench."))
    huge = folder / "huge.yaml"
    with open(huge, "wb") as handle:
        handle.truncate(50_000_000)
    bomb = folder / "bomb.yaml"
    lines = ["a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, 10):
        lines.append(f"{chr(97 + i)}: &{chr(97 + i)} [{', '.join([f'*{chr(96 + i)}'] * 9)}]")
    bomb.write_text("\n".join(lines) + "\n")
    deep = folder / "deep.yaml"
    deep.write_text("version: 1\njoints: " + "{a: " * 20000 + "1" + "}" * 20000 + "\n")
    os.mkfifo(folder / "pipe.urdf")
    fifo = folder / "fifo.yaml"
    fifo.write_text("version: 1\nurdf: pipe.urdf\n")
    n = 1500
    links = "".join(f'<link name="l{i}"/>' for i in range(n + 1))
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        f'<origin xyz="0 0 0.01"/><axis xyz="0 1 0"/><limit lower="-1" upper="1"/></joint>\n'
        for i in range(n))
    chain_urdf = folder / "chain.urdf"
    chain_urdf.write_text(f'<robot name="chain">{links}\n{joints}</robot>\n')
    chain_yaml = folder / "chain.yaml"
    chain_yaml.write_text("version: 1\njoints:\n" + "".join(
        f"  - {{name: j{i}{f', parent: j{i - 1}' if i else ''}, axis: [0, 1, 0], "
        f"xyz: [0, 0, 0.01], limits: [-1, 1]}}\n" for i in range(n))
        + f"effectors:\n  - {{name: tip, joint: j{n - 1}}}\n")
    legal = "keyframes:\n" + "".join(
        f"  - {{time: {i * 0.01:.2f}, pose: {{j1: 0.1, j2: 0.2, j3: 0.3}}}}\n" for i in range(18000))

    ms = 1e3
    rows = [
        ("refuse a 50 MB config (size cap)", median_time(_refused(huge), args.repeats) * ms, "ms"),
        ("refuse an alias bomb (10^9 values)", median_time(_refused(bomb), args.repeats) * ms, "ms"),
        ("refuse 20,000 nested mappings", median_time(_refused(deep), args.repeats) * ms, "ms"),
        ("refuse a FIFO as urdf:", median_time(_refused(fifo), args.repeats) * ms, "ms"),
        ("load a 1,500-joint URDF chain", median_time(lambda: load_arm(chain_urdf), args.repeats), "s"),
        ("load the same chain from YAML", median_time(lambda: load_arm(chain_yaml), args.repeats), "s"),
    ]
    for label, value, unit in rows:
        print(f"{label:<38}{value:9.3f} {unit}")
    bounded = median_time(lambda: Document(legal, "legal.yaml"), args.repeats)
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    plain = median_time(lambda: yaml.load(legal, Loader=loader), args.repeats)
    print(f"legal document, {len(legal) / 2**20:.1f} MiB, ~200,000 values:")
    print(f"  {'bounded Document (lines recorded)':<36}{bounded:9.3f} s")
    print(f"  {'plain yaml.load, ' + loader.__name__:<36}{plain:9.3f} s   ratio {bounded / plain:.2f}")
    _round_trip(legal, chain_yaml, folder, args.repeats)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{'peak memory (ru_maxrss)':<38}{peak:9.0f} MiB")


def _round_trip(legal: str, chain_yaml: Path, folder: Path, repeats: int) -> None:
    """What a save into an existing file costs, and what ruamel.yaml's round-trip mode (the
    library not adopted) would cost and keep, measured in the same run when it is installed."""
    ms = 1e3
    chain = load_arm(chain_yaml)
    edited = replace(chain, poses=(("bent", chain.tree.zero_pose().replace({"j7": 0.5})),))
    target = folder / "saved.yaml"

    def save_merged():
        shutil.copy(chain_yaml, target)
        save_arm(edited, target)

    def save_fresh():
        target.unlink(missing_ok=True)
        save_arm(edited, target)

    print("saving the 1,500-joint YAML chain with one pose added:")
    print(f"  {'merged into the existing file':<36}{median_time(save_merged, repeats) * ms:9.1f} ms")
    print(f"  {'written fresh (no file yet)':<36}{median_time(save_fresh, repeats) * ms:9.1f} ms")
    spans = median_time(lambda: YamlText(legal, "legal.yaml"), repeats)
    print(f"  {'legal document as YamlText (spans)':<36}{spans:9.3f} s")
    try:
        from ruamel.yaml import YAML
    except ImportError:
        print("ruamel.yaml not installed: its round-trip mode not measured")
        return
    rt = YAML()
    rt.preserve_quotes = True
    rt.width = 4096
    ruamel = median_time(lambda: rt.load(legal), max(1, repeats // 2))
    bounded = median_time(lambda: Document(legal, "legal.yaml"), repeats)
    print(f"  {'ruamel.yaml round-trip load':<36}{ruamel:9.3f} s   ratio {ruamel / bounded:.2f} "
          f"to the bounded Document")
    files = sorted((ROOT / "configs").glob("*.yaml")) + sorted((ROOT / "examples").glob("*.yaml"))
    kept = 0
    for path in files:
        out = io.StringIO()
        rt.dump(rt.load(path.read_text()), out)
        kept += out.getvalue() == path.read_text()
    print(f"  ruamel.yaml load + dump, unchanged: {kept} of {len(files)} bundled files byte for byte "
          f"(robopose's merge: all)")


if __name__ == "__main__":
    main()
