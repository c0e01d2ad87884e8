# A tiny study that runs the whole DAG in well under 2 minutes (used by the tests).
# Its own tree (results/tiny/: per-packing files, dataset, figures), so it never replaces the
# default study's results/dataset.nc or figures.
results_root: results/tiny
n_discs: 24
mu: [0.001, 0.3]
pressures: [1.0e-4, 1.0e-3]
seeds: 2
dos:
  zero_tol: 1.0e-9
  bins: {w_min: 0.0, w_max: 3.0, n: 30}
  omega_star_bandwidth: 0.1
  bootstrap: 20
figures:
  soft_scale: 0.04
  fig4: {seed: 0, vectors: 3}
