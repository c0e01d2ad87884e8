# A first look in about 5 minutes on 2 cores: the default grid (7 mu x 5 p) at N = 128,
# 3 seeds (105 packings, 502 jobs). At this N the lowest mode of the box (w ~ 0.05) lies above most w*, so fig2a shows
# upper limits and rarely a fit: the w*(dz) law needs N = 1000 (the default config.yaml).
#   snakemake -j2 --configfile configs/quick.yaml
# Its own tree (its bandwidth differs from the default's): results/quick/.
results_root: results/quick
n_discs: 128
seeds: 3
dos:
  zero_tol: 1.0e-9
  bins: {w_min: 0.0, w_max: 3.0, n: 60}
  omega_star_bandwidth: 0.05
  bootstrap: 200
