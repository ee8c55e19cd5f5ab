# Conda environment with the same pinned versions as requirements.txt.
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
      - pyyaml==6.0.4
      - snakemake==9.27.1
      - snakemake-executor-plugin-cluster-generic==1.0.9
      - pytest==9.2.0
      - pytest-xdist==3.9.0
      - pytest-benchmark==5.3.1
      - ruff==0.17.7
      - snakefmt==2.1.0
