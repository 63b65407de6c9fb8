title: "armtraj: trajectory generation for serial manipulators, reproduced"
author: the armtraj team
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [".venv", "venv", "_build", "src", "tests", "benchmarks", "README.md", "**/.ipynb_checkpoints", ".pytest_cache", ".hypothesis"]

execute:
  execute_notebooks: force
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

sphinx:
  config:
    numfig: false
    html_show_copyright: true
    suppress_warnings: ["mystnb.unknown_mime_type"]
