# Gearbox noise pipeline: from gear geometry, torque and speed to dynamic bearing loads.
#
#   snakemake                               the default study (config/config.yaml)
#   snakemake --configfile study.yaml       another study, alone (not merged into the default)
#   snakemake -s path/to/Snakefile --configfile study.yaml
#                                           from any folder; results under the working folder
#                                           (the default study there: --config default_study=true)
#
# The rules hold no logic: every value comes from one function of pipeline.workflow.
import os

from snakemake_interface_executor_plugins.settings import DeploymentMethod
from snakemake.utils import min_version

from pipeline import workflow as wf

# One BLAS thread per job: Snakemake runs jobs side by side, and threaded BLAS on small
# dense problems then oversubscribes the cores (10-25x slower Campbell loops under load).
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")
# No HDF5 file locks: every result file has one writer (its job) and is read only once
# complete, and on shared file systems (NFS, Lustre: cluster runs) HDF5's locks fail
# ("unable to lock file"). The jobs inherit the variable, on a cluster node as well (each job
# runs this Snakefile again).
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

min_version("8.0")

# Snakemake's own report (`snakemake --report report.html`): this description, and the figures
# the rules flag with report(...), captioned from report/captions/.
report: "report/workflow.rst"

# The study, read again strictly (duplicate keys, tabs, yes/no: pipeline/config/yaml_text.py)
# in place of Snakemake's own reading; without --configfile the default study, in the
# workflow's folder or with --config default_study=true (pipeline.workflow.study_config).
wf.use_study(config, workflow.overwrite_configfiles, workflow.config_settings.config,
             workflow.basedir)
STUDY = wf.load_study(config, wf.study_dir(workflow.overwrite_configfiles, workflow.basedir))

# Start of every rule's command: the conda environment's `python` under
# --software-deployment-method conda, else the interpreter running Snakemake.
PYTHON = wf.interpreter(DeploymentMethod.CONDA in workflow.deployment_settings.deployment_method,
                        workflow.basedir)

# Snakemake's recorded params of an output: a job whose record holds its slice's hash is not
# compared with its result file (pipeline.workflow.slice_hash names the changed keys).
RECORDED = wf.recorded_params(workflow)

wildcard_constraints:
    **wf.WILDCARDS


include: "rules/ste.smk"
include: "rules/stiffness.smk"
include: "rules/model.smk"
include: "rules/basis.smk"
include: "rules/modes.smk"
include: "rules/response.smk"
include: "rules/spectra.smk"
include: "rules/findings.smk"
include: "rules/report.smk"


rule all:
    default_target: True
    input:
        wf.all_targets(STUDY),
