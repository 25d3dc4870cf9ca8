"""The wheel carries every subpackage and the data files Tabula reads at run time."""

from __future__ import annotations

import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_every_subpackage_is_listed_in_pyproject():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "tabula").rglob("__init__.py")}
    assert found | {"tabula.domains", "tabula.examples"} == listed


def test_wheel_holds_domains_and_language_data(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(ROOT)], check=True)
    (wheel,) = tmp_path.glob("tabula-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"tabula/domains/home.json", "tabula/domains/office.json", "tabula/language/data/lexnames",
            "tabula/commands/synthesize.py", "tabula/examples/groceries.json", "tabula/examples/maps/store.pgm",
            "tabula/examples/maps/store.yaml", "tabula/studio/static/index.html", "tabula/studio/static/js/main.js", "tabula/studio/static/js/files.js",
            "tabula/studio/static/studio.css"} <= names
