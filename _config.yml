title: "armtraj: trajectory generation for serial manipulators, reproduced"
author: the armtraj team
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [".venv", "venv", "_build", "src", "tests", "benchmarks", "README.md", "**/.ipynb_checkpoints", ".pytest_cache", ".hypothesis"]

execute:
  # cache: `make book` starts from an empty _build and first executes every notebook, in
  # parallel, into _build/.jupyter_cache (book/_tools/preexecute.py); the build then takes the
  # outputs from there. A notebook whose code changed since is executed again by the build.
  execute_notebooks: cache
  timeout: 300
  allow_errors: false

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_download_button: false

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  thebe: false
  colab_url: ""

parse:
  myst_enable_extensions:
    - dollarmath
    - amsmath
    - colon_fence
    - deflist

bibtex_bibfiles:
  - book/references.bib

sphinx:
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - sphinx.ext.napoleon
  # book/_ext: offline_mathjax serves MathJax 3 from _static (no CDN) and strips remote
  # assets (thebe's CDN loader); armtraj_autosummary gives autosummary the canonical name of
  # every object and the API page's discovered tables (stubs in book/_generated, not
  # committed); keep_numfig makes `numfig: false` below stick (sphinx_jupyterbook_latex
  # forces it on).
  local_extensions:
    offline_mathjax: book/_ext
    armtraj_autosummary: book/_ext
    keep_numfig: book/_ext
  config:
    numfig: false
    html_show_copyright: true
    suppress_warnings: ["mystnb.unknown_mime_type", "etoc.toctree"]
    mathjax_path: mathjax/tex-mml-chtml.js
    html_static_path: ["book/_static"]
    html_css_files: ["armtraj.css"]
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    autodoc_member_order: bysource
    templates_path: ["book/_templates"]
    autosummary_generate: true
    autosummary_ignore_module_all: false
    autosummary_imported_members: false
    autosummary_context:
      separate: ["armtraj.paper"]
    bibtex_default_style: plain
    bibtex_reference_style: label
