"""A real browser for the built book: headless Debian ``chromium`` driven by Playwright.

The tests need ``chromium`` on PATH (``apt-get install -y chromium``) and a built
book in ``_build/html`` (``make book``). Without them they are skipped with a
message saying so; with ``ARMTRAJ_REQUIRE_BROWSER=1`` (set by ``.ci/run``) a
missing browser or book is a failure instead. Playwright never downloads a
browser here: it starts the system ``chromium`` (``executable_path``).
"""

from __future__ import annotations

import os

import pytest

from book_browser import BUILD, CHROMIUM_ARGS, ENABLE_HINT, REQUIRE_ENV, chromium_path, skipped, unavailable


@pytest.fixture(scope="session")
def browser():
    exe = chromium_path()
    if exe is None:
        unavailable("`chromium` is not on PATH")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        unavailable("the `playwright` package is not installed (pip install -r requirements.txt)")
    if not (BUILD / "index.html").is_file():
        unavailable(f"the book is not built ({BUILD / 'index.html'} is missing)")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS, headless=True)
        try:
            yield b
        finally:
            b.close()


def pytest_report_header(config):
    exe = chromium_path()
    state = f"chromium at {exe}" if exe else f"chromium not found ({ENABLE_HINT})"
    return f"browser test: {state}; {REQUIRE_ENV}={os.environ.get(REQUIRE_ENV, '')!r}; book: {BUILD}"


def pytest_terminal_summary(terminalreporter):
    if skipped:
        terminalreporter.write_sep("-", "browser test skipped")
        terminalreporter.write_line(skipped[0])
