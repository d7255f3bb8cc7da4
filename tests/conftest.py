from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SPECS = sorted((ROOT / "specs").glob("*.toml"))


def own_mini(folder: Path) -> Path:
    """A copy in ``folder`` of the validation MINI (a spec that fixes its whole design) and
    the parts file it reads, for tests that edit or sweep it."""
    import shutil

    for name in ("mini-cooper-se-2022.toml", "parts.toml"):
        shutil.copy(ROOT / "validation" / name, folder / name)
    return folder / "mini-cooper-se-2022.toml"


@pytest.fixture
def spec_text() -> str:
    """The city-car spec as text, for tests that break one key of a real spec."""
    return (ROOT / "specs" / "city-car.toml").read_text()
