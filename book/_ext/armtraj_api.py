"""Sphinx extension: the ``armtraj-api`` directive, one autodoc section per public module.

The modules are discovered from the installed package (every module or subpackage whose
dotted name has no part starting with ``_``), so a new module of ``armtraj`` appears on
the API page without editing it. Use it inside ``{eval-rst}`` in a MyST page::

    ```{eval-rst}
    .. armtraj-api::
    ```

The page is re-read when the list of modules changes (autodoc already re-reads it when
a documented module's source changes).
"""

from __future__ import annotations

import importlib
import pkgutil

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

PACKAGE = "armtraj"
#: Reading order of the page; modules not named here follow alphabetically.
ORDER = (
    "armtraj.symbolic",
    "armtraj.kinematics",
    "armtraj.trajectory",
    "armtraj.via",
    "armtraj.limits",
    "armtraj.mapping",
    "armtraj.paper",
    "armtraj.paper.plots",
)


def public_modules(package: str = PACKAGE) -> list[str]:
    """Dotted names of the public modules of ``package``, in :data:`ORDER` then alphabetically."""
    pkg = importlib.import_module(package)
    names = [
        info.name
        for info in pkgutil.walk_packages(pkg.__path__, prefix=f"{package}.")
        if not any(part.startswith("_") for part in info.name.split("."))
    ]

    def rank(name: str):
        for i, head in enumerate(ORDER):
            if name == head or name.startswith(head + "."):
                return (i, name != head, name)
        return (len(ORDER), False, name)

    return sorted(names, key=rank)


class ArmtrajApi(SphinxDirective):
    """Emit a titled ``automodule`` section for every public module of armtraj."""

    has_content = False
    required_arguments = 0

    def run(self) -> list[nodes.Node]:
        modules = public_modules()
        # remembered per page, compared with the package on the next build
        if not hasattr(self.env, "armtraj_api_pages"):
            self.env.armtraj_api_pages = {}
        self.env.armtraj_api_pages[self.env.docname] = tuple(modules)
        lines = []
        for name in modules:
            title = f"``{name}``"
            lines += [title, "-" * len(title), "", f".. automodule:: {name}", "   :members:", ""]
        container = nodes.section()
        container.document = self.state.document
        nested_parse_with_titles(self.state, StringList(lines, source=self.get_source_info()[0]), container)
        return container.children


def _outdated(app, env, added, changed, removed):
    """Re-read the API page when a module was added to or removed from armtraj."""
    pages = getattr(env, "armtraj_api_pages", {})
    now = tuple(public_modules()) if pages else ()
    return [doc for doc, seen in pages.items() if seen != now and doc in env.found_docs]


def _purge(app, env, docname):
    getattr(env, "armtraj_api_pages", {}).pop(docname, None)


def _merge(app, env, docnames, other):
    if not hasattr(env, "armtraj_api_pages"):
        env.armtraj_api_pages = {}
    env.armtraj_api_pages.update(getattr(other, "armtraj_api_pages", {}))


def setup(app):
    app.add_directive("armtraj-api", ArmtrajApi)
    app.connect("env-get-outdated", _outdated)
    app.connect("env-purge-doc", _purge)
    app.connect("env-merge-info", _merge)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
