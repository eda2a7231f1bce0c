# Table of contents of the ftjam book (Jupyter Book 1.x, sphinx-external-toc).
# Parts are captioned and numbered; numbering runs on across parts.
format: jb-book
root: book/intro
parts:
  - caption: The problem
    numbered: true
    chapters:
      - file: book/jam
  - caption: Theory
    numbered: true
    chapters:
      - file: book/planar
      - file: book/branch_velocities
      - file: notebooks/screws
      - file: book/restored_jacobian
      - file: book/single_case
      - file: book/two_jams
      - file: notebooks/one_failure
      - file: book/many_cases
      - file: notebooks/axis_sets
  - caption: The paper's example
    numbered: true
    chapters:
      - file: book/example_reconstruction
      - file: notebooks/example
  - caption: Derivations
    numbered: true
    chapters:
      - file: notebooks/symbolic
  - caption: Beyond the paper
    numbered: true
    chapters:
      - file: notebooks/study
      - file: book/where_and_what_kind
      - file: book/cost
      - file: notebooks/own_manipulator
      - file: book/after_the_jam
  - caption: For the classroom
    numbered: true
    chapters:
      - file: notebooks/interactive
      - file: book/instructor
  - caption: Reference
    numbered: true
    chapters:
      - file: book/notation
      - file: book/glossary
      - file: book/algorithm
      - file: book/api/index
        sections:
          - file: book/api/screws
          - file: book/api/jacobians
          - file: book/api/failure
          - file: book/api/combination
          - file: book/api/planar
          - file: book/api/equations
          - file: book/api/description
          - file: book/api/kinematics
          - file: book/api/model
          - file: book/api/reproduction
          - file: book/api/symbolic
          - file: book/api/study
          - file: book/api/recovery
          - file: book/api/design
          - file: book/api/interactive
          - file: book/api/plotting
          - file: book/api/cli
          - file: book/api/exercises
          - file: book/api/checks
      - file: book/bibliography
