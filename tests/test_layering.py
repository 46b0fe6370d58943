"""The framework knows no problem and no optimizer: no module under harness/ imports ``problems`` or
``optimizers``, or names them in a dotted import string (the way figures and studies are dispatched)."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

HARNESS = Path(__file__).resolve().parent.parent / "harness"
PLUGIN_PACKAGES = ("problems", "optimizers")
DOTTED = re.compile(r"\b(?:%s)\.[A-Za-z_]\w*" % "|".join(PLUGIN_PACKAGES))


def _offences(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            names = [node.module or ""] if node.level == 0 else []
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            found += [f"line {node.lineno}: names {m!r}" for m in DOTTED.findall(node.value)]
            continue
        else:
            continue
        found += [f"line {node.lineno}: imports {n}" for n in names if n.split(".")[0] in PLUGIN_PACKAGES]
    return found


@pytest.mark.parametrize("path", sorted(HARNESS.rglob("*.py")), ids=lambda p: str(p.relative_to(HARNESS)))
def test_framework_module_knows_no_plugin(path):
    assert not _offences(path), f"{path.relative_to(HARNESS.parent)}: {_offences(path)}"


def test_the_check_catches_both_kinds(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text('import problems.bearing_only\nfrom optimizers import x\nTARGET = "problems.validation:Y"\n')
    assert len(_offences(bad)) == 3


def test_importing_the_framework_imports_no_plugin():
    code = (
        "import sys, harness, harness.running.app, harness.report, harness.report.draw, harness.bench, harness.testing\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('problems', 'optimizers')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_compose_works_after_import_harness():
    code = (
        "import harness\nfrom hydra import compose, initialize_config_dir\nfrom harness.config import CONFIG_DIR\n"
        "with initialize_config_dir(config_dir=CONFIG_DIR, version_base='1.3'):\n"
        "    cfg = compose(config_name='config', overrides=['optimizer=mopso'])\n"
        "print(cfg.optimizer._target_, cfg.seed)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["optimizers.mopso.MOPSO", "0"]


# ------------------------------------------------------------------------------------------ the framework's layers
#: the framework's layers, lowest first (docs/architecture.md): a module may import its own layer and those below
LAYERS = (
    ("contract", ("harness.api", "harness.budget", "harness.checks", "harness.compiled")),
    ("indicators", ("harness.indicators",)),
    ("config", ("harness.config",)),
    ("results", ("harness.results",)),
    ("report", ("harness.report",)),
    ("running", ("harness.running",)),
    ("commands", ("harness.archive", "harness.plot", "harness.bench", "harness.reproduce", "harness.testing",
                  "harness.__main__")),
)


def layer_of(module: str) -> int | None:
    """The index in :data:`LAYERS` of a dotted framework module (``None``: the package root, or not ours)."""
    for index, (_, prefixes) in enumerate(LAYERS):
        if any(module == p or module.startswith(p + ".") for p in prefixes):
            return index
    return None


def _module_name(path: Path) -> str:
    parts = path.relative_to(HARNESS.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _upward_imports(path: Path) -> list[str]:
    """The imports of ``path`` that reach a higher layer than its own (lazy imports in functions included)."""
    own = layer_of(_module_name(path))
    if own is None:
        return []
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            # ``from harness import x`` imports the module harness.x; ``from harness.y import z`` a name of harness.y
            names = [f"{node.module}.{a.name}" for a in node.names] if node.module == "harness" else [node.module]
        else:
            continue
        for name in names:
            target = layer_of(name)
            if target is not None and target > own:
                found.append(f"line {node.lineno}: {LAYERS[own][0]} imports {name} ({LAYERS[target][0]})")
    return found


def test_every_framework_module_has_a_layer():
    loose = [_module_name(p) for p in HARNESS.rglob("*.py") if layer_of(_module_name(p)) is None]
    assert loose == ["harness"], f"modules in no layer of LAYERS: {loose}"


@pytest.mark.parametrize("path", sorted(HARNESS.rglob("*.py")), ids=lambda p: str(p.relative_to(HARNESS)))
def test_framework_module_imports_no_higher_layer(path):
    assert not _upward_imports(path), f"{path.relative_to(HARNESS.parent)}: {_upward_imports(path)}"


def test_the_layer_check_catches_an_upward_import(tmp_path, monkeypatch):
    bad = HARNESS / "indicators" / "metrics.py"
    text = "from harness.results.records import read_records\n\ndef f():\n    from harness import plot\n"
    monkeypatch.setattr(Path, "read_text", lambda self, encoding=None: text if self == bad else Path.read_text(self))
    assert len(_upward_imports(bad)) == 2
