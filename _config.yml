# Jupyter Book 1.x configuration (jupyter-book >=1.0.4,<2).
#
# Build (from the repository root):
#   python tools/build_book.py
# writes the Sphinx configuration jupyter-book makes of this file and _toc.yml
# (`jupyter-book config sphinx`, into _build/sphinx/conf.py) and runs `sphinx-build -j 2 -E -a -W
# -n --keep-going` with quiet kernels: Sphinx reads two chapters at a time, and myst-nb executes
# each chapter while Sphinx reads it (inline, below), so that the {eval} roles of the prose are
# evaluated by the chapter's own kernel. `jupyter-book build` has no option for parallel
# reading; `jupyter-book build . --all -W -n --keep-going` builds the same book one chapter at a
# time.
#
# The built HTML loads no resource from the network: MathJax and the Jupyter
# widgets embed bundle are vendored in book/_static/vendored (tools/vendor_assets.sh),
# and launch, repository, comment and analytics features are off.
# Keep assets in book/_static, never in a top-level _static/: jupyter-book adds
# every .js and .css file found under <root>/_static to every page.

title: "Retrofit of railway bridges with viscoelastic dampers"
author: "The vedlib authors"
copyright: "2026"
logo: ""

# The source directory is the repository root; only the files listed in _toc.yml
# are documents.
only_build_toc_files: true
exclude_patterns:
  - _build
  - .venv
  - .git
  - .ci
  - .pytest_cache
  - "**/__pycache__"
  - "*.egg-info"
  - "**.ipynb_checkpoints"
  - README.md
  - vedlib
  - tests
  - data
  - tools
  - book/_static

execute:
  # Each chapter is executed while Sphinx reads it, in a kernel of its own, cell after cell;
  # an {eval}`name` role in a Markdown cell shows the value `name` has in that kernel at that
  # point (myst-nb's inline mode: the one way it evaluates {eval}, which JupyterLab renders
  # too, with jupyterlab-myst). Nothing is cached: a change in vedlib shows on the next
  # build. Build with `--all`: a chapter is executed when Sphinx reads it.
  execute_notebooks: inline
  timeout: 600
  allow_errors: false
  raise_on_error: true
  run_in_temp: false
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath
    - substitution
  myst_url_schemes: [mailto, http, https]

html:
  favicon: ""
  use_edit_page_button: false
  use_repository_button: false
  use_issues_button: false
  # Off: sphinx-multitoc-numbering numbers the sections across the parts of a numbered table of
  # contents, and _toc.yml is not numbered. (sphinx-external-toc loads it all the same; it
  # declares no safety for parallel reading, and tools/sphinx_parallel_read.py declares it for
  # the version reviewed.)
  use_multitoc_numbering: false
  home_page_in_navbar: true
  baseurl: ""
  extra_footer: ""
  announcement: ""
  analytics:
    google_analytics_id: ""
    plausible_analytics_domain: ""
  comments:
    hypothesis: false
    utterances: false

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  thebe: false
  colab_url: ""
  deepnote_url: ""

repository:
  url: ""
  path_to_book: ""
  branch: main

latex:
  latex_engine: xelatex
  # Off: sphinx-jupyterbook-latex only shapes LaTeX/PDF output (the book is built as HTML), and
  # it declares no safety for parallel reading, so loaded it would make Sphinx read the pages
  # one by one.
  use_jupyterbook_latex: false

sphinx:
  # The exercises of chapters 1-7 (exercise, solution-start/solution-end). Listed here as jupyter-book
  # documents it, and again in `extensions` below: that explicit list replaces jupyter-book's own,
  # extra_extensions included.
  extra_extensions:
    - sphinx_exercise
  # The book's own extension (tools/sphinx_parallel_read.py, its folder put on sys.path): the
  # documents of `read_alone` below are read first, alone; the others two at a time, ordered by
  # `read_cost`.
  local_extensions:
    sphinx_parallel_read: tools
  config:
    # Appendix A.4 times code while it is built: it is read (and executed) before the other
    # chapters, with no other chapter's kernel running beside it; the others are then read two
    # at a time (tools/sphinx_parallel_read.py). Docnames: paths without their suffix.
    read_alone:
      - book/a4_performance
    # Seconds each chapter executes (myst-nb's "Executed notebook in" lines of the builds of
    # 2026-12-25 on a 2-core VM, scaled to a quiet machine; 6.3, 6.4, 7 and 8 estimated again
    # after their verdicts moved to refined maxima, issue 35; 6.4 and 8 timed alone again after
    # issue 37's changes: 45 s and 146 s). They only order the reading, so
    # that the two readers end together, and the chapters of the test suite (conftest.py), the
    # longest first: a stale figure slows the build, it changes no page.
    read_cost:
      book/intro: 0
      book/01_introduction: 5
      book/02_retrofit_configuration: 3
      book/03_planar_model: 8
      book/04_equations_of_motion: 5
      book/05_sensitivity: 13
      book/06_1_damping_requirement: 7
      book/06_2_auxiliary_beam_and_damper: 10
      book/06_3_temperature_range: 40
      book/06_4_rules: 45
      book/06_5_signature: 9
      book/06_vinival: 4
      book/07_conclusions: 30
      book/08_beyond_vinival: 150
      book/a1_verification: 13
      book/a2_data_and_sources: 9
      book/a3_numbers: 14
      book/a5_reconstruction: 31
      book/a6_notation: 1
      # read alone, first (read_alone): its figure orders only the test suite's files (conftest.py)
      book/a4_performance: 28
    # Relative to the repository root (the Sphinx configuration directory);
    # the contents are copied to _build/html/_static/.
    html_static_path: ["book/_static"]
    # Relative to _static/ in the built site.
    mathjax_path: vendored/mathjax/tex-chtml.js
    # Standalone widget embed bundle (no require.js, never loads modules from a
    # CDN); added by myst-nb only to pages that carry widget state.
    nb_ipywidgets_js:
      vendored/jupyter-widgets/embed.js: {}
    # Maps the widgets' MathJax 2 typeset call onto MathJax 3 (see the file).
    html_js_files:
      - widgets-mathjax3.js
      # The 2-DOF widget of chapter 5 (plain JavaScript, nothing from the network); a page
      # without a <div class="vedlib-twodof"> runs none of it.
      - twodof-widget.js
    html_show_sourcelink: false
    # `$$...$$` inside a paragraph is display math (jupyter-book ignores this key
    # under `parse:`).
    myst_dmath_double_inline: true
    # An explicit colour mode: with none the theme logs a console error on first visit.
    html_context:
      default_mode: light
    # jupyter-book's default extensions without sphinx_thebe: live code needs a
    # remote kernel, and sphinx-thebe 0.3.1 writes its inline script twice (a
    # JavaScript SyntaxError on every page). sphinx_comments stays (jupyter-book
    # always sets comments_config); with both services off it adds nothing.
    extensions:
      - sphinx_togglebutton
      - sphinx_copybutton
      - myst_nb
      - jupyter_book
      - sphinx_comments
      - sphinx_external_toc
      - sphinx.ext.intersphinx
      - sphinx_design
      - sphinx_book_theme
      - sphinx_exercise
      - sphinx_parallel_read
