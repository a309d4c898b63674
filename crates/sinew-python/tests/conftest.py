"""Shared fixtures: the repository's models and scenarios, the `sinew` command."""

import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    """The repository root (models/, scenarios/)."""
    return ROOT


@pytest.fixture(scope="session")
def sinew_bin() -> str:
    """The `sinew` command line program: $SINEW_BIN, else the release build in
    $CARGO_TARGET_DIR or target/, else `sinew` on PATH. A missing program is a
    failure, not a skip: the comparisons with the CLI are part of the suite."""
    candidates = [os.environ.get("SINEW_BIN")]
    target = os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target"))
    candidates.append(str(pathlib.Path(target) / "release" / "sinew"))
    candidates.append(shutil.which("sinew"))
    for c in candidates:
        if c and os.access(c, os.X_OK):
            return c
    pytest.fail("the sinew program was not found: build it (cargo build --release -p sinew) or set SINEW_BIN")


def short_scenario(root: pathlib.Path, tmp: pathlib.Path, name: str, duration: float) -> pathlib.Path:
    """A copy of scenarios/<name>.yaml in `tmp` with its `duration` replaced and
    its model path made absolute (for the command line, which has no overrides)."""
    text = (root / "scenarios" / f"{name}.yaml").read_text()
    lines = []
    for line in text.splitlines():
        if line.startswith("duration:"):
            line = f"duration: {duration}"
        elif line.startswith("model:"):
            rel = line.split(":", 1)[1].split("#")[0].strip()
            line = f"model: {(root / 'scenarios' / rel).resolve()}"
        lines.append(line)
    out = tmp / f"{name}_short.yaml"
    out.write_text("\n".join(lines) + "\n")
    return out
