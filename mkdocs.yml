site_name: artiplan
site_description: Automated planning for robot manipulation of articulated objects
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  hooks/

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
  palette:
    primary: indigo

hooks:
  - docs/hooks/cli_reference.py
  - docs/hooks/api_reference.py
  - docs/hooks/examples.py

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.details

validation:
  nav:
    omitted_files: info
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn

nav:
  - Home: index.md
  - Tutorials:
      - First plan in one minute: tutorials/first-plan.md
      - The robot loop: tutorials/robot-loop.md
      - The robot loop in physics: tutorials/physics.md
      - Driving it from ROS 2: ros.md
  - How-to guides:
      - Generate instances and suites: how-to/generate.md
      - Validate plans: how-to/validate.md
      - Reproduce the paper's figures: how-to/reproduce-paper.md
      - Use artiplan from unified-planning: how-to/unified-planning.md
      - Add a planner, formulation, arm, suite: how-to/extend.md
      - Fuzz the commands: how-to/fuzz.md
      - Depth perception: depth-perception.md
      - Ropes (physics): rope.md
      - Landmarks: landmarks.md
  - Reference:
      - Command line: reference/cli.md
      - Exit codes: reference/exit-codes.md
      - File formats: reference/file-formats.md
      - Output files: reference/output-files.md
      - Planners: reference/planners.md
      - Solving and supported PDDL: reference/solving.md
      - Python API: reference/api/index.md
      - Long examples: reference/examples.md
      - OWL ontology: ontology.md
  - Explanation:
      - The two models: explanation/models.md
      - Exactness: explanation/exactness.md
      - The physics world: explanation/physics.md
      - Joint limits: explanation/joint-limits.md
      - Ropes: explanation/ropes.md
      - Multi-dimensional joints (3D): explanation/spatial.md
      - Limits and bad values: explanation/limits.md
      - "Layout: the layers": explanation/layout.md
