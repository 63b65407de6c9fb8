"""Sphinx extension: keep the book's ``numfig`` setting for the HTML build.

``sphinx_jupyterbook_latex`` (loaded by Jupyter Book 1) sets ``numfig = True`` in
``config-inited`` for every builder, so ``numfig: false`` in ``_config.yml`` was
ignored and each caption read "Fig. 4 Fig. 6: ...": Sphinx's running number in
front of the paper's figure number. This extension records the configured value
before that handler runs and puts it back after it (the book builds HTML only).
"""

from __future__ import annotations


def _remember(app, config) -> None:
    app.keep_numfig_value = config.numfig


def _restore(app, config) -> None:
    config.numfig = app.keep_numfig_value


def setup(app):
    app.connect("config-inited", _remember, priority=100)  # before sphinx_jupyterbook_latex (500)
    app.connect("config-inited", _restore, priority=900)  # after it
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
