"""The README's settings table is the one scripts/settings_table.py makes from the code, and the README
keeps the test command CI runs."""
import os
import sys

from tests.conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "scripts"))
import settings_table  # noqa: E402


def test_settings_table_matches_the_code():
    readme = open(os.path.join(ROOT, "README.md")).read()
    assert settings_table.table() in readme, "README's settings table: regenerate with scripts/settings_table.py"
    command = "bash scripts/setup.sh && bash scripts/sanitize.sh && python3 -m pytest"
    assert command in readme
    assert open(os.path.join(ROOT, ".ci", "run")).read().strip().endswith(command)
