# Table of contents (jb-book format).
# To add a chapter: put the notebook in notebooks/ (or a page in book/) and add
# a `- file: <path without extension>` line below, in reading order.
format: jb-book
root: book/intro
# Chapters are numbered in reading order (the effect pages as sections of chapter 9),
# so that figures are numbered per chapter: "Fig. 7.1" (numfig_secnum_depth in _config.yml).
options:
  numbered: true
chapters:
  - file: notebooks/01_driveline_modes
  - file: notebooks/02_engine_excitation
  - file: notebooks/03_driveline_forced_response
  - file: notebooks/04_coupled_vehicle
  - file: notebooks/05_road_seat_comfort
  - file: notebooks/06_clutch_stick_slip
  - file: notebooks/07_shunt_shuffle
  - file: notebooks/08_shift_transients
  - file: notebooks/09_missing_physics
    sections:
      - file: notebooks/effects/gear_lash
      - file: notebooks/effects/clutch_stick_slip
      - file: notebooks/effects/coulomb_friction
      - file: notebooks/effects/engine_mount_compliance
      - file: notebooks/effects/tire_compliance
      - file: notebooks/effects/hooke_joint
      - file: notebooks/effects/nonlinear_stiffness
      - file: notebooks/effects/cubic_stiffness
      - file: notebooks/effects/none
  # - file: notebooks/02_...
  - file: book/api
    sections:
      - file: book/api/core
      - file: book/api/linear
      - file: book/api/signals
      - file: book/api/nonlinear
      - file: book/api/metrics
      - file: book/api/identification
      - file: book/api/viz
      - file: book/api/papers
      - file: book/api/tools
  - file: book/bibliography
