"""The README's settings table lists every setting under its one name and flag."""
import os

from cudapt.settings import SETTINGS
from tests.conftest import ROOT


def test_settings_table_matches_the_code():
    readme = open(os.path.join(ROOT, "README.md")).read()
    rows = {line.split("|")[1].strip(): line for line in readme.splitlines() if line.startswith("| `")}
    for s in SETTINGS:
        assert f"| `{s.name}` | `{s.flag}` |" in readme, s.name
        assert rows[f"`{s.name}`"].rstrip().endswith(f"| {s.help} |"), s.name
    command = "bash scripts/setup.sh && bash scripts/sanitize.sh && python3 -m pytest"
    assert command in readme
    assert open(os.path.join(ROOT, ".ci", "run")).read().strip().endswith(command)
