"""Execute the book's notebooks in parallel into jupyter-book's execution cache, before the build.

``make book`` runs this, then ``jupyter-book build`` with ``execute_notebooks: cache``:
the build finds every notebook's outputs in ``_build/.jupyter_cache`` (matched by
the hash of its code) instead of executing the notebooks one after another. A
notebook that fails here is not cached, so the build executes it again itself and
reports the error (``-W`` fails the build). Uses jupyter-cache's own parallel
executor, one process per core.

Usage: ``python book/_tools/preexecute.py [CACHE_DIR]`` from the repository root.
"""

from __future__ import annotations

import sys
from pathlib import Path

import yaml
from jupyter_cache import get_cache
from jupyter_cache.executors import load_executor

ROOT = Path(__file__).resolve().parents[2]


def toc_notebooks(toc: Path = ROOT / "_toc.yml") -> list[Path]:
    """The ``.ipynb`` files of the table of contents, in its order."""
    found = []

    def walk(node):
        if isinstance(node, dict):
            if "file" in node:
                path = ROOT / (node["file"] + ".ipynb")
                if path.exists():
                    found.append(path)
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(yaml.safe_load(toc.read_text()))
    return found


def main(cache_dir: str = "_build/.jupyter_cache") -> int:
    config = yaml.safe_load((ROOT / "_config.yml").read_text())["execute"]
    cache = get_cache(str(ROOT / cache_dir))
    for path in toc_notebooks():
        cache.add_nb_to_project(str(path))
    result = load_executor("local-parallel", cache=cache).run_and_cache(
        timeout=config.get("timeout", 300), allow_errors=config.get("allow_errors", False)
    )
    for record in cache.list_cache_records():
        seconds = record.data.get("execution_seconds")
        if seconds is not None:
            print(f"executed {Path(record.uri).relative_to(ROOT)} in {seconds:.2f} s")
    print(f"pre-executed {len(result.succeeded)} notebooks; failed (the build re-runs and reports them): "
          f"{sorted(map(str, result.excepted + result.errored)) or 'none'}")
    return 0


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cache_dir", nargs="?", default="_build/.jupyter_cache",
                    help="jupyter-cache directory, relative to the repository root (default _build/.jupyter_cache)")
    sys.exit(main(ap.parse_args().cache_dir))
