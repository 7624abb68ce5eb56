"""robopose.sim is an independent second implementation: it must never import the driver."""

import ast
from pathlib import Path

import robopose.sim

ALLOWED = ("robopose.sim", "robopose.model", "robopose.config", "robopose.errors")


def test_sim_imports_only_model_config_and_errors_from_robopose():
    package = Path(robopose.sim.__file__).parent
    offenders = []
    for path in sorted(package.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module]
            for name in names:
                if name.startswith("robopose") and not name.startswith(ALLOWED):
                    offenders.append(f"{path.name}: {name}")
    assert offenders == []
