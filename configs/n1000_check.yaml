# A reduced N = 1000 study (3 mu x 4 p x 2 seeds) that tests the w*(dz) relation where it is
# resolvable; about 10 minutes on 2 cores here. Use with
#   snakemake -j2 --configfile configs/n1000_check.yaml
n_discs: 1000
mu: [0.001, 0.3, 1000]
pressures: [1.41e-6, 1.0e-5, 1.0e-4, 1.0e-3]
seeds: 2
dos:
  zero_tol: 1.0e-9
  bins: {w_min: 0.0, w_max: 3.0, n: 60}
  omega_star_bandwidth: 0.02   # 3000 modes per packing allow a finer smoothing than N = 128
  bootstrap: 200
