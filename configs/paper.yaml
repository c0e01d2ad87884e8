# The paper's scale (for a cluster): N = 1000, 30 seeds, more pressures. Use with
#   snakemake --configfile configs/paper.yaml --profile <your cluster profile>
# Its own tree (results/paper/: packings, dataset, figures, claims page), beside the default study's.
results_root: results/paper
n_discs: 1000
mu: [0.001, 0.01, 0.1, 0.3, 1, 10, 1000]
pressures: [1.41e-6, 3.0e-6, 1.0e-5, 2.4e-5, 1.0e-4, 2.4e-4, 1.0e-3]
seeds: 30
