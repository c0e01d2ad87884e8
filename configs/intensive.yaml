# The intensive study (issue #29): are z and n_m properties of the protocol and (mu, p), or do
# they move with the box? Every protocol at N = 256, 1000 (16 seeds) and 4000 (6 seeds), at
# the points where the finite-size study saw n_m move (mu = 0.3, p = 1e-4) and their
# neighbours. Protocols: the base (config.yaml's, the fixed damping) and each candidate cause
# varied alone from it (fricjam.studies.preparation.protocol_design), plus the earlier default.
#   snakemake -j2 --configfile configs/intensive.yaml
#   python -m fricjam report intensive --out docs/results/intensive.md
# Writes results/intensive/ (intensive.nc, figures/fig_intensive); the base protocol's
# packings are the shared per-packing files (results/packings/N*/..., the default study's at
# N = 1000).
study: intensive
n_discs: 256
seeds: 16
mu: [0.01, 0.3]
pressures: [1.0e-5, 1.0e-4]
preparation:
  axes:
    # the pressure's relaxation time growing with the box side, tau_p = 10 (N / 1000)^(1/2)
    # tau_c (equal to the base at N = 1000): the barostat against the box's sound-crossing time
    barostat_time_ref_n: [1000]
    barostat_rate: [1.0e-4]                   # the compression's rate cap, 10x below the base's
    gamma_g@damping_p_ref=0.00024: [0.1]      # the drag, 2x the base's (long waves damped more)
    phi_init: [0.3]                           # a more dilute start (more contacts made on the way)
    # the damping at the contacts instead of on each disc (issue #28): pairwise dashpots
    # gamma_n = gamma_t = 0.1 in the base's physical units (p_ref = 2.4e-4) with a drag floor
    # 0.005 for the rattlers; it acts on relative motion, not on the long waves of a larger box
    gamma_n+gamma_t@gamma_g=0.005: [0.1]
  extra:
    # the earlier default: every damping in the units of the contact at the target p
    # (preset scaled_damping, fricjam.params.SCALED_DAMPING); kept as one protocol compared
    # beside the base (the fixed damping), since the page asks whether any protocol makes n_m
    # intensive, the earlier one included (issue #40 keeps it only where protocols are compared)
    scaled_damping: {gamma_g: 0.3, damping_p_ref: null}
  sizes:
    - {n_discs: 1000, seeds: 16}
    - {n_discs: 4000, seeds: 6}
