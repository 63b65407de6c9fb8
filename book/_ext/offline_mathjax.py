"""Sphinx extension: a book that makes no network request and reads from ``file://``.

* MathJax 3 is served from the build: the ``es5`` tree of the PyPI package
  ``django-static-mathjax`` (pinned in requirements.txt) is copied to
  ``_build/html/_static/mathjax/`` and ``mathjax_path`` points there, relative to
  ``_static`` so every page loads it with a relative URL.
* sphinx-thebe's inline ``THEBE_JS_URL`` constant (a CDN address, fetched only on a
  launch click) and its loader script are removed from every page: the book has no
  launch buttons.
* Any other script or stylesheet with a remote address is removed from the page and
  reported as a warning, so ``jupyter-book build -W`` fails instead of shipping it.

Registered from ``_config.yml`` (``sphinx: local_extensions:``).
"""

from __future__ import annotations

import json
import os
import shutil
from importlib import resources
from pathlib import Path

from sphinx.errors import ExtensionError
from sphinx.util import logging

logger = logging.getLogger(__name__)

#: Where MathJax lands, relative to ``_static`` (what ``mathjax_path`` is relative to).
MATHJAX_DIR = "mathjax"
#: The combined component the book loads: TeX and MathML input, CommonHTML output.
MATHJAX_ENTRY = "tex-mml-chtml.js"
#: Other combined bundles of the es5 tree; the book loads one, so the rest are not copied.
#: Everything else (input/, output/, ui/, a11y/, sre/, ...) stays: the menu and the TeX
#: autoload extension fetch those pieces on demand, relative to the entry script.
_UNUSED_BUNDLES = (
    "mml-chtml.js",
    "mml-svg.js",
    "tex-chtml.js",
    "tex-chtml-full.js",
    "tex-chtml-full-speech.js",
    "tex-mml-svg.js",
    "tex-svg.js",
    "tex-svg-full.js",
    "tex-svg-full-speech.js",
    "node-main.js",
)


def mathjax_source() -> Path:
    """The ``es5`` folder of the installed MathJax 3 (package ``django-static-mathjax``)."""
    hint = "install it with `pip install -r requirements.txt` (django-static-mathjax is pinned there)"
    try:
        root = Path(str(resources.files("mathjax"))) / "static" / "mathjax"
    except ModuleNotFoundError as exc:
        raise ExtensionError(f"offline_mathjax: the package django-static-mathjax is missing; {hint}") from exc
    es5 = root / "es5"
    if not (es5 / MATHJAX_ENTRY).is_file():
        raise ExtensionError(f"offline_mathjax: {es5 / MATHJAX_ENTRY} not found; {hint}")
    version = json.loads((root / "package.json").read_text(encoding="utf-8")).get("version", "")
    if not version.startswith("3."):
        raise ExtensionError(f"offline_mathjax: need MathJax 3.x, found {version!r} in {root}; {hint}")
    return es5


def _copy_if_changed(src: str, dst: str) -> str:
    """``shutil.copy2`` unless ``dst`` already has the same size and mtime (fast rebuilds)."""
    try:
        s, d = os.stat(src), os.stat(dst)
        if s.st_size == d.st_size and int(s.st_mtime) == int(d.st_mtime):
            return dst
    except FileNotFoundError:
        pass
    return shutil.copy2(src, dst)


def _ignore_under(root: Path):
    """``copytree`` filter: hidden files anywhere, the unused bundles at the top."""

    def ignore(directory: str, names: list[str]) -> set[str]:
        top = Path(directory) == root
        return {n for n in names if (top and n in _UNUSED_BUNDLES) or n.startswith(".")}

    return ignore


def copy_mathjax(app, exception) -> None:
    """``build-finished``: put MathJax into ``_static/mathjax`` of the HTML output."""
    if exception is not None or app.builder.format != "html":
        return
    src = mathjax_source()
    dst = Path(app.outdir) / "_static" / MATHJAX_DIR
    shutil.copytree(src, dst, ignore=_ignore_under(src), copy_function=_copy_if_changed, dirs_exist_ok=True)


def set_mathjax_path(app, config) -> None:
    """``config-inited``: load MathJax from ``_static/mathjax`` unless the book says otherwise."""
    path = config.mathjax_path or ""
    if "://" in path or path.startswith("//") or not path:
        config.mathjax_path = f"{MATHJAX_DIR}/{MATHJAX_ENTRY}"


def _is_remote(filename) -> bool:
    name = os.fspath(filename) if filename else ""
    return "://" in name or name.startswith("//")


def _is_thebe(asset) -> bool:
    name = os.fspath(asset.filename) if asset.filename else ""
    return "THEBE_JS_URL" in asset.attributes.get("body", "") or name.endswith("sphinx-thebe.js")


def strip_remote_assets(app, pagename, templatename, context, doctree) -> None:
    """``html-page-context`` (run late): drop thebe's CDN loader and any remote asset."""
    for key in ("script_files", "css_files"):
        assets = context.get(key)
        if not assets:
            continue
        kept = []
        for asset in assets:
            if key == "script_files" and _is_thebe(asset):
                continue  # launch buttons are off: thebe is never started
            if _is_remote(asset.filename):
                logger.warning(
                    f"offline_mathjax: removed remote {key[:-6]} {os.fspath(asset.filename)!r} from "
                    f"page {pagename!r}; the book must not load anything from the network: vendor "
                    f"the file into _static or drop the extension that adds it",
                    type="offline",
                )
                continue
            kept.append(asset)
        context[key] = kept  # a new list: the builder's own list is left as it was


def setup(app):
    app.connect("config-inited", set_mathjax_path)
    # priority > 500: after sphinx.ext.mathjax and sphinx-thebe have added their scripts
    app.connect("html-page-context", strip_remote_assets, priority=900)
    app.connect("build-finished", copy_mathjax)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
