# Conda environment with the runtime pins of requirements.txt (its pip list is that file's,
# checked by tests/test_packaging.py): the jobs' environment (rules' `conda:`, with
# --use-conda) and a conda user's environment for the study.
# Development tools are not here: pip install -r requirements-dev.txt for tests and lint.
# conda env create -f environment.yml && conda activate primsel && pip install --no-deps -e .
name: primsel
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.4.6
      - scipy==1.17.1
      - pandas==3.1.2
      - matplotlib==3.11.2
      - numba==0.68.1
      - ompl==2.0.1
      - scikit-learn==1.9.1
      - threadpoolctl==3.8.0
      - jsonschema==4.26.0
      - pyyaml==6.0.4
      - yourdfpy==0.0.60
      - snakemake==9.27.1
      - snakemake-executor-plugin-cluster-generic==1.0.9
