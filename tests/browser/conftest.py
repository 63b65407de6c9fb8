"""A real browser for the built book: headless Debian ``chromium`` driven by Playwright.

The tests need ``chromium`` on PATH (``apt-get install -y chromium``) and a built
book in ``_build/html`` (``make book``; ``ARMTRAJ_BOOK_HTML=<dir>`` points them at
another build). Without them they are skipped with a message saying so; with
``ARMTRAJ_REQUIRE_BROWSER=1`` (set by ``.ci/run``) a missing browser or book is a
failure instead. Playwright never downloads a browser here: it starts the system
``chromium`` (``executable_path``).

Everything the tests share is here, handed to them as fixtures (the project runs
pytest with ``--import-mode=importlib``, under which a test module cannot import a
helper module beside it): ``book`` (where the build is, its pages, how to skip),
``browser``, and the ``path`` parameter, one per built page.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: The built book; ARMTRAJ_BOOK_HTML points the test at another build (a scratch copy's _build/html).
BUILD = Path(os.environ.get("ARMTRAJ_BOOK_HTML") or ROOT / "_build" / "html").resolve()
#: The reader's window the layout checks use (Playwright's default width, stated explicitly).
VIEWPORT = {"width": 1280, "height": 800}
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
#: Folders of the build that hold assets, not pages.
SKIP_DIRS = {"_static", "_sources", "_images", "_downloads"}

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


def is_redirect(path: Path) -> bool:
    return 'http-equiv="refresh"' in path.read_text(encoding="utf-8", errors="replace")[:2000].lower()


def built_pages() -> list[Path]:
    if not BUILD.is_dir():
        return []
    return sorted(
        p for p in BUILD.rglob("*.html") if not SKIP_DIRS & set(p.relative_to(BUILD).parts) and not is_redirect(p)
    )


@dataclass(frozen=True)
class Book:
    """The built book under test and how to give up on it."""

    build: Path
    pages: list[Path]
    viewport: dict
    skip_dirs: set

    required = staticmethod(required)
    unavailable = staticmethod(unavailable)
    is_redirect = staticmethod(is_redirect)

    def page_id(self, path: Path) -> str:
        return path.relative_to(self.build).as_posix()


PAGES = built_pages()


def pytest_generate_tests(metafunc):
    """One test per built page for every test that takes ``path``."""
    if "path" in metafunc.fixturenames:
        metafunc.parametrize("path", PAGES, ids=[p.relative_to(BUILD).as_posix() for p in PAGES])


@pytest.fixture(scope="session")
def book() -> Book:
    return Book(BUILD, PAGES, VIEWPORT, SKIP_DIRS)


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
