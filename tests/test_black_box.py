"""The black-box rule: exploration code cannot import ground truth or world internals.

The rule is an import-linter contract in pyproject.toml. The first test runs it on the real
package; the second proves it bites: a copy of the package with one forbidden import fails.
"""

import shutil
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHECK = textwrap.dedent("""
    import sys
    from importlinter.cli import lint_imports
    sys.exit(lint_imports(config_filename="pyproject.toml", no_cache=True))
""")


def lint(cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", CHECK], cwd=cwd, capture_output=True, text=True,
                          env={"PYTHONPATH": str(cwd), "PATH": "/usr/bin:/bin"})


def contract() -> dict:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    return config["tool"]["importlinter"]["contracts"][0]


def test_contract_covers_every_exploration_package_and_the_oracle():
    c = contract()
    assert c["type"] == "forbidden"
    assert {"exploreai.oracle", "exploreai.world", "exploreai.thor", "exploreai.doom"} <= set(c["forbidden_modules"])
    for package in ("app", "bridge", "exploration", "ekb", "perception", "brain", "decisions", "diff"):
        if (ROOT / "exploreai" / package).is_dir():
            assert f"exploreai.{package}" in c["source_modules"], package


def test_package_keeps_the_contract():
    result = lint(ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "KEPT" in result.stdout


def test_a_forbidden_import_breaks_the_contract(tmp_path):
    shutil.copytree(ROOT / "exploreai", tmp_path / "exploreai", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    (tmp_path / "exploreai" / "exploration" / "cheat.py").write_text(
        "from exploreai.oracle import WorldOracle  # peeks at ground truth\n")
    result = lint(tmp_path)
    assert result.returncode != 0
    assert "BROKEN" in result.stdout and "exploreai.exploration.cheat" in result.stdout
