# The preparation study: does the protocol's damping or compression bring the packings to the
# paper's phase diagram (fig1: approach to the line as p -> 0, n_m dropping at high p with a
# bimodal n_m at mu = 0.001, p = 2.4e-4, larger n_m for stronger damping)?
#   snakemake -j2 --configfile configs/preparation.yaml
# Writes results/preparation/ only: preparation.nc over (protocol, N, mu, p, seed) with the
# protocol values as coordinates, and figures/. Protocols: the base protocol (config.yaml's
# `protocol`, whose packings are the shared files) and each axis below varied alone from it
# (fricjam.studies.preparation.protocol_design); every packing classified with config.yaml's contact
# rule (classify.eps_f, rattler_rule).
study: preparation
# The protocol of this study's results: the scaled damping (every damping in the units of the
# contact at the target pressure), the default before issue #27 (fricjam.params.PROTOCOL_PRESETS).
# Why it stays the scaled damping: this study compares protocols, and its page sets each one
# beside this base; the paper's fixed damping is one of the protocols compared (the axis
# gamma_g@damping_p_ref below). Scaled-damping results are kept only where a page compares
# protocols (issue #40).
protocol: {preset: scaled_damping}
n_discs: 256
mu: [0.001, 0.01, 0.1, 0.3, 1000]
pressures: [1.41e-6, 1.0e-5, 2.4e-4, 1.0e-3]
seeds: 16
preparation:
  axes:
    gamma_g: [0.03, 3.0]            # drag 10x below and above the base's 0.3 [1/tau_c]
    # The paper's "fixed viscous damping" (model §3): the drag in the physical units of the
    # contact at p = 2.4e-4 (damping_p_ref), the same physical drag at every p; relative to
    # the contact at p it is gamma_g (2.4e-4 / p)^(1/6). At p = 2.4e-4 the scan over gamma_g
    # is the scan that chose the preset fixed_damping (gamma_g = 0.05: the most even split of
    # the bimodal n_m at mu = 0.001, p = 2.4e-4 at N = 1000; benchmarks/RESULTS.md §26).
    gamma_g@damping_p_ref=0.00024: [0.03, 0.05, 0.07, 0.1, 0.14]
    # Damping at the contacts (issue #28): pairwise dashpots gamma_n = gamma_t (model §3) with
    # a drag floor gamma_g = 0.005 for the rattlers, which no contact damps (a tenth of the
    # fixed drag, a sixtieth of the base's), in the physical units of p_ref = 2.4e-4 and in
    # the target's. At p = 2.4e-4 the two are one protocol (run twice: a check, seed by seed).
    gamma_n+gamma_t@gamma_g=0.005,damping_p_ref=0.00024: [0.05, 0.1, 0.2]
    gamma_n+gamma_t@gamma_g=0.005: [0.05, 0.1, 0.2]
  # What it costs (this machine, benchmarks/RESULTS.md §30, §33): a job starts in about 2 s,
  # more than most N = 256 packings take, so the design is chosen by its number of jobs (4487).
  # Every protocol runs at the two high pressures, where the paper's n_m drops and turns
  # bimodal and where the damping decides n_m; the base, two physical drags (0.05, 0.1: the
  # damping observation at every p) and the contact dashpots 0.1 in either units at every p.
  # Left out, with where their numbers are: the target-units drag at p <= 1e-5 (gamma_g = 3
  # changes neither n_m nor dz there, 9.4x the steps: RESULTS §20.4); the explicit contact
  # dashpots (their dt cap costs 28x; the pairwise update gives the same n_m and dz: §31.3)
  # and the barostat's rate and time (§17, §20.4); the physical drag 0.3 (n_m saturated from
  # 0.14 on: §26.2); dashpots 0.3 and more (n_m near 1 at every high p: §31.6).
  pressures_of:
    gamma_g=0.03: [2.4e-4, 1.0e-3]
    gamma_g=3: [2.4e-4, 1.0e-3]
    gamma_g=0.03@damping_p_ref=0.00024: [2.4e-4, 1.0e-3]    # the window's edges: where n_m changes
    gamma_g=0.07@damping_p_ref=0.00024: [2.4e-4, 1.0e-3]
    gamma_g=0.14@damping_p_ref=0.00024: [2.4e-4, 1.0e-3]
    gamma_n+gamma_t=0.05@gamma_g=0.005,damping_p_ref=0.00024: [2.4e-4, 1.0e-3]   # around the window
    gamma_n+gamma_t=0.2@gamma_g=0.005,damping_p_ref=0.00024: [2.4e-4, 1.0e-3]
    # the target-units family at 1e-3 only: at 2.4e-4 it is the physical one to the bit (the
    # two 0.1 protocols there: the same n_m seed by seed)
    gamma_n+gamma_t=0.05@gamma_g=0.005: [1.0e-3]
    gamma_n+gamma_t=0.2@gamma_g=0.005: [1.0e-3]
  # The base and the fixed-damping preset again at the paper's N, at every pressure, and the
  # physical drag's window (0.07, 0.14) at the two high pressures: the axis at N = 1000 too
  # (the N = 1000 scan of 0.05-0.14 that chose the preset: benchmarks/RESULTS.md §26.2).
  large:
    n_discs: 1000
    seeds: 16
    protocols: [base, gamma_g=0.05@damping_p_ref=0.00024, gamma_g=0.07@damping_p_ref=0.00024,
                gamma_g=0.14@damping_p_ref=0.00024]
