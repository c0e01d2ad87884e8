# The gentleness ladder (issue #50, the ledger's claim 1 under its controls): does a gentle
# enough preparation reach the generalized isostaticity line as p -> 0? The paper claims it "for
# sufficiently gentle preparation methods"; the approach study (configs/approach.yaml) runs one
# protocol. Here the protocol is the axis: rungs of gentleness, each varied alone from the base
# (config.yaml's protocol, the fixed damping gamma_g = 0.05 / tau_c(2.4e-4)), each down to the
# approach study's smallest p, with the two known limits through the same fit:
# mu = 1000 (z -> 3, n_m = 0: dz -> 0) and mu = 0 exactly (z -> 4).
#   snakemake -j2 gentle --configfile configs/gentle.yaml
#   python -m fricjam report approach --out docs/results/approach.md
# Writes results/gentle/ (gentle.nc, the preparation table over (protocol, N, mu, p, seed);
# gentle_fits.nc, the fits per rung with their controls and the mobilization threshold,
# fricjam.studies.gentle; figures/). The base rung's packings are the shared per-packing files
# (results/packings/N256/..., the approach study's at mu = 0.01, 0.1, 0.3).
study: gentle
n_discs: 256
mu: [0.0, 0.01, 0.1, 0.3, 1000]
pressures: [1.0e-4, 3.0e-5, 1.0e-5, 3.0e-6, 1.41e-6, 6.0e-7, 3.0e-7]
seeds: 16
preparation:
  axes:
    # the drag a decade above the base's, in the base's physical units (p_ref = 2.4e-4). The
    # overdamped preparation's steps grow about as gamma_g: at N = 256, mu = 0.1, p = 3e-7,
    # 0.305 M steps at 0.05 and 2.25 M at 0.5; 5 and 50 would take about 20 M and 200 M steps a
    # packing (benchmarks/gentle_cost.py, RESULTS §46), which is why they are not run here
    gamma_g: [0.5]
    # a compression 10x slower: the box's strain rate cap and the pressure's relaxation time
    barostat_rate@barostat_time=100: [1.0e-4]
    # damping at the contacts instead of on each disc: pairwise dashpots, drag floor 0.005
    gamma_n+gamma_t@gamma_g=0.005: [0.1]
    # the stopping tolerance at the base's drag (the base is 1e-6)
    tol_f: [1.0e-4, 1.0e-8]
  # seeds sized by each rung's cost at this session's budget (RESULTS §46 gives the seeds each
  # rung would need for SE(dz) <= 0.01 at the smallest p, and what they would cost)
  seeds_of:
    gamma_g=0.5: 4
    barostat_rate=0.0001@barostat_time=100: 4
    gamma_n+gamma_t=0.1@gamma_g=0.005: 6
    tol_f=0.0001: 8
    tol_f=1e-08: 6
