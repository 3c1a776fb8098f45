# The software of every rule, for `snakemake --software-deployment-method conda` (a rule says
# `conda: "../envs/kirigami.yaml"`): Python 3.11 and the project installed by pip through the pinned
# constraints, the same stack as `make setup` builds in .venv (constraints.txt: Linux x86_64, Python 3.11).
#
# The two paths are relative to the folder pip runs in, the folder of the environment file: Snakemake
# creates the environment from a copy of this file in <project>/.snakemake/conda/, conda runs pip there,
# and `../..` is the project from both that folder and workflow/envs/ (`conda env create -f` by hand).
# With a --conda-prefix elsewhere, create the environment by hand or point the two paths at the project.
# The install is editable, so a job runs the checkout's src/kirigami, the code Snakemake's rerun
# triggers (plot_code, script:) look at; the environment is rebuilt only when this file changes.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python =3.11
  - pip
  - pip:
      - -c ../../constraints.txt
      - -e ../..
