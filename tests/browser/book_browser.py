"""Where the built book is and whether the browser test must run (shared by conftest and the tests)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "_build" / "html"
REQUIRE_ENV = "ARMTRAJ_REQUIRE_BROWSER"
ENABLE_HINT = (
    "install the browser with `apt-get install -y chromium` and build the book with `make book`; "
    f"set {REQUIRE_ENV}=1 to make this a failure instead of a skip"
)
#: chromium flags for a headless run as root, offline (see shared TOOLING.md)
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

#: skip messages, repeated in the terminal summary
skipped: list[str] = []


def required() -> bool:
    return os.environ.get(REQUIRE_ENV, "") == "1"


def unavailable(reason: str):
    """Skip (or fail, when the browser test is required) with ``reason`` and how to enable the test."""
    message = f"browser test not run: {reason}; {ENABLE_HINT}"
    if required():
        pytest.fail(message, pytrace=False)
    skipped.append(message)
    pytest.skip(message)


def chromium_path() -> str | None:
    return shutil.which("chromium")
