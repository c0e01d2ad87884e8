# Conda environment for `snakemake --sdm conda`; a plain venv run (README) ignores it.
channels: [conda-forge]
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r ../requirements.lock
      - -e ..
