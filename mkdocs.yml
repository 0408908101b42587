# `make docs` builds the site into site/: the README as its home page (scripts/mkdocs_hooks.py),
# the pages of docs/ in this order (the tests run their examples in it too), and the API.
site_name: svgshade
site_description: Cel shades for SVG line drawings, from one click (Hudon et al., 2018)
docs_dir: docs
theme:
  name: material
  features: [navigation.sections, content.code.copy]
hooks:
  - scripts/mkdocs_hooks.py
markdown_extensions:
  - tables
  - toc:
      permalink: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            show_source: false
            docstring_style: sphinx
            members_order: source
nav:
  - Home: index.md
  - command-line.md
  - jobs.md
  - previews.md
  - sweeps.md
  - inkscape.md
  - studio.md
  - python.md
  - constructions.md
  - how-it-works.md
  - benchmarks.md
  - tests.md
  - bad-input.md
  - credits.md
  - api.md
