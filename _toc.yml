# Table of contents (sphinx-external-toc, jb-book format).
format: jb-book
root: book/intro
parts:
  - caption: Chapters
    # Not numbered by Sphinx: each heading carries the paper's own number (5, 5.1, 6.3, ...), so
    # that no heading, sidebar entry or cross-reference shows two numbers ("5. 5", "6.8. 6.3").
    numbered: false
    chapters:
      - file: book/01_introduction
      - file: book/02_retrofit_configuration
      - file: book/03_planar_model
      - file: book/04_equations_of_motion
      - file: book/05_sensitivity
      - file: book/06_vinival
        sections:
          - file: book/06_1_damping_requirement
          - file: book/06_2_auxiliary_beam_and_damper
          - file: book/06_3_temperature_range
          - file: book/06_4_rules
          - file: book/06_5_signature
      - file: book/07_conclusions
      - file: book/08_beyond_vinival
  - caption: Appendices
    numbered: false
    chapters:
      - file: book/a1_verification
      - file: book/a2_data_and_sources
      - file: book/a3_numbers
      - file: book/a4_performance
      - file: book/a5_reconstruction
      - file: book/a6_notation
