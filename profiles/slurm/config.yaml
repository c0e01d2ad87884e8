# Snakemake on a SLURM cluster (snakemake-executor-plugin-slurm; install it with
# pip install -c requirements.lock -e ".[slurm]"):
#   snakemake --workflow-profile profiles/slurm --configfile configs/paper.yaml
# Every rule declares runtime (minutes), mem_mb and cpus_per_task itself (rules/*.smk),
# sized from measurements as functions of N and p (rules/common.smk), so nothing here
# overrides them. Tried against a real single-node SLURM (tests/slurm/).
executor: slurm
jobs: 500                  # jobs in the queue at once
latency-wait: 60           # shared file systems can be slow to show a finished file
rerun-incomplete: true
# Reruns follow the stage versions the rules carry as params (fricjam.versions), not the text
# of a rule's command: a new option in a shell line (pack's --threads) reruns nothing.
rerun-triggers: [mtime, params, input, software-env]
keep-going: true
retries: 1                 # a job killed at its time limit is resubmitted once
printshellcmds: false
# Clusters without an accounting database (as in tests/slurm): no account, and squeue, not
# sacct, for the job status (with sacct and no accounting the plugin waits forever).
# On a cluster with accounting, remove these two lines.
slurm-no-account: true
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20
# One cluster job per (mu, p, seed) for its short per-packing steps: classify, the dynamical
# matrices and their spectra (connected through the classes file, so they form one group).
# A group job asks for the cores of its widest layer unless constrained: with one core, its
# steps run one after another in a 1-CPU job (they take seconds each).
cores: 1
groups:
  - classify=spectrum
  - dynmat=spectrum
  - dos=spectrum
  - vectors=spectrum
