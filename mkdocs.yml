site_name: rotbeam
site_description: Nonlinear dynamics of rotating flexible beams on a rigid hub
docs_dir: docs
exclude_docs: |
  /hooks/
hooks:
  - docs/hooks/mathml.py   # TeX -> MathML at build time: no JavaScript, no CDN
  - docs/hooks/architecture.py   # the architecture page's tables, read from the code
strict: true
theme:
  name: mkdocs
  navigation_depth: 3
  highlightjs: false   # no CDN: the site builds and reads offline
extra_css:
  - css/math.css
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
