# Jupyter Book 1.x configuration of the ftjam book.
# Build: `make book` (jupyter-book build . -W -n --keep-going): warnings are errors, every
# reference must resolve and a failing cell stops the build.
title: "Fault tolerance to joint jam: backup joints for parallel manipulators"
author: The ftjam developers
copyright: "2026"
logo: ""

# Only the documents named in _toc.yml are built; the library, the tests, the build output
# and the local MathJax copy are never read as pages.
only_build_toc_files: true
exclude_patterns:
  - _build
  - .venv
  - .git
  - .github
  - .ci
  - .pytest_cache
  - .hypothesis
  - .ruff_cache
  - "**.ipynb_checkpoints"
  - "*.egg-info"
  - ftjam
  - tests
  - scripts
  - book/_extra
  - book/_ext
  - README.md

execute:
  # The chapters in book/ are MyST-NB text notebooks, executed by the build through the
  # jupyter-cache in _build/.jupyter_cache: `make book` empties it first, so the numbers their
  # prose quotes (via glue) are always freshly computed, and a second build into the same
  # output (the single page printed by `make pdf`) reuses those executions instead of running
  # every chapter again. The .ipynb notebooks in notebooks/ are not executed by the build:
  # pytest's nbval run guarantees that their stored outputs equal a fresh execution.
  execute_notebooks: cache
  exclude_patterns:
    - "notebooks/*.ipynb"
  raise_on_error: true
  timeout: 120
  stderr_output: show

parse:
  myst_enable_extensions:
    - colon_fence
    - dollarmath
    - amsmath
    - deflist
    - substitution

html:
  use_multitoc_numbering: true
  home_page_in_navbar: true
  use_repository_button: false
  use_edit_page_button: false
  use_issues_button: false

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  colab_url: ""
  thebe: false

bibtex_bibfiles:
  - book/references.bib

sphinx:
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    # Numbered, referable exercises and solutions; `:class: dropdown` folds a solution, and
    # the gated form (solution-start ... solution-end) folds its code cells and outputs too.
    # FTJAM_HIDE_SOLUTIONS=1 builds without solutions (book/_ext/ftjam_sphinx.py).
    - sphinx_exercise
  local_extensions:
    ftjam_sphinx: book/_ext
  config:
    # MathJax 3 from the copy kept in book/_extra/mathjax (Apache 2.0, see its LICENSE):
    # html_extra_path copies it to the root of the HTML output, and mathjax_path is
    # relative to _static/. No page loads anything from a CDN.
    html_extra_path:
      - book/_extra
    mathjax_path: ../mathjax/tex-mml-chtml.js
    # Equations are numbered across the whole book without a chapter prefix, so the labels
    # eq-01 ... eq-20 show the paper's own numbers (1) ... (20).
    numfig_secnum_depth: 0
    math_numfig: true
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    # API pages from the numpydoc docstrings.
    autodoc_member_order: bysource
    autodoc_typehints: none
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    napoleon_use_rtype: false
    napoleon_preprocess_types: false
    # -n (nitpicky) with no network for intersphinx: the numpydoc type descriptions of the
    # docstrings ("array_like, shape (3,)", "sequence of int", "tuple (elev, azim)",
    # "numpy.ndarray", {"outward", "inward"}) are split by Sphinx into words that it then
    # tries to resolve as classes. These words are not targets; only they are ignored:
    # - py:class names that start in lower case and have no dot (every class of ftjam is
    #   CamelCase, so a wrong class name still fails), numbers, one-letter sizes (K, N_a, "K colors");
    # - quoted values and None/True/False;
    # - objects of numpy, scipy, matplotlib, sympy and the standard library (no intersphinx
    #   offline: they cannot be linked).
    # A wrong function, module or ftjam class name in a role still fails the build.
    nitpick_ignore_regex:
      - ["py:class", "[a-z][\\w-]*( [\\w.-]+)*|[0-9]+|[A-Z](_\\w+)?( [\\w.-]+)*"]
      - ["py:class", "\\{?(\"[^\"]*\"|'[^']*')\\}?|None|True|False"]
      - ["py:.*", "(numpy|np|scipy|matplotlib|mpl_toolkits|sympy|argparse|pathlib)(\\.\\w+)+"]
      - ["py:class", "Axes|Axes3D|Figure|Colormap|Path"]
      - ["py:mod", "argparse|numpy|scipy|sympy|matplotlib"]
    suppress_warnings:
      - myst.domains
