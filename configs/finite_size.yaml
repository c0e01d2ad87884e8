# The finite-size study: do z, n_m, dz and w* have a large-box limit, and does the approach to
# the line z = 3 + n_m survive a large box (issue #40)? Slip spectra (by slicing above N = 1000)
# and the classification at N = 256, 1000, 4000, 16000 under the paper's protocol (the fixed
# damping, as the default study); seeds so that each (mu, p) pools >= 16000 discs and has at
# least 8 seeds (63, 16, 8, 8: n_m's seed-to-seed spread is 0.026 at N = 16000, so 2 seeds would
# leave SE(n_m) ~ 0.02); p = 1.41e-6 up to N = 4000, and at N = 16000 for mu = 1000 only (a point
# beyond the grid, on fig5 beside the fit). Writes results/finite_size/ only (per-N datasets, the
# point's dataset and fig5); the per-packing files are shared with the other studies (N = 1000:
# the default study's).
#   snakemake -j2 --configfile configs/finite_size.yaml
study: finite_size
# The protocol: the paper's fixed viscous damping, the default's (fricjam.params.PROTOCOL_PRESETS).
protocol: {preset: fixed_damping}
mu: [0.001, 0.3, 1000]
pressures: [1.0e-4, 1.0e-5]
finite_size:
  n_discs: [256, 1000, 4000, 16000]
  pooled_discs: 16000
  min_seeds: 8
  low_pressure: 1.41e-6
  low_pressure_max_n: 4000
  # two more pressures up to N = 4000, classified without spectra, so that with 1.41e-6, 1e-5
  # and 1e-4 each N has five pressures <= 1e-4 for dz = dz0 + A p^alpha: is dz0 N-independent?
  approach_pressures: [3.0e-6, 2.4e-5]
  # N = 16000 only at mu = 1000, the cheapest resolved w* below dz = 0.1 (RESULTS 21.5, 22.6)
  beyond_grid:
    - {n_discs: 16000, mu: 1000, p: 1.41e-6, seeds: 2}
  # Points packed and classified without spectra; the page's tables and finite-size laws read
  # their classes files. N = 64000 where n_m fell fastest with N (mu = 0.3, p = 1e-5; slicing its
  # spectrum would take hours). At a size of the grid an entry gives that (N, mu, p) seeds
  # 0 ... seeds-1 in all (the spectra's seeds are the first of them), so that SE(n_m) <= 0.01 and
  # SE(dz) <= 0.02 (issue #40): seeds = 1.1-1.5 x the page's "seeds for the bounds" at the grid's
  # seeds (63, 16, 8, 8), the margin for the spread's own error (N = 16000, mu = 0.001, p = 1e-4
  # took two rounds, 24 then 64: its spread grew with the seeds); mu = 0.001 at p = 1e-4 and
  # 1e-5 is bimodal in n_m at N <= 1000 (seed-to-seed SD 0.2-0.5), hence its hundreds of seeds.
  # Thousands of small packings: benchmarks/seeds_in_one_process.py (RESULTS §44.2).
  classify_only:
    - {n_discs: 64000, mu: 0.3, p: 1.0e-5, seeds: 2}
    - {n_discs: 256, mu: 0.001, p: 1.41e-6, seeds: 200}
    - {n_discs: 256, mu: 0.001, p: 1.0e-5, seeds: 720}
    - {n_discs: 256, mu: 0.001, p: 1.0e-4, seeds: 2400}
    - {n_discs: 256, mu: 0.3, p: 1.0e-4, seeds: 126}
    - {n_discs: 1000, mu: 0.001, p: 1.0e-5, seeds: 24}
    - {n_discs: 1000, mu: 0.001, p: 1.0e-4, seeds: 640}
    - {n_discs: 1000, mu: 0.3, p: 1.0e-4, seeds: 76}
    - {n_discs: 4000, mu: 0.001, p: 1.0e-4, seeds: 70}
    - {n_discs: 4000, mu: 0.3, p: 1.41e-6, seeds: 12}
    - {n_discs: 4000, mu: 0.3, p: 1.0e-5, seeds: 12}
    - {n_discs: 4000, mu: 0.3, p: 1.0e-4, seeds: 24}
    - {n_discs: 16000, mu: 0.001, p: 1.0e-4, seeds: 64}
  # step 6: what moves n_m during the creep (fricjam.studies.creep). Each preparation rerun with its
  # trace (the same packing), counting the contact events onto and off the Coulomb cap at the
  # target pressure, at the protocol's check_every; mu = 1000 left out (n_m ~ 0 there).
  creep:
    - {mu: 0.3, p: 1.0e-5, n_discs: [256, 1000, 4000, 16000], seeds: 6}
    - {mu: 0.3, p: 1.0e-4, n_discs: [256, 1000, 4000, 16000], seeds: 4}
    - {mu: 0.001, p: 1.0e-5, n_discs: [256, 1000, 4000], seeds: 4}
dos:
  method: auto
  zero_tol: 1.0e-9
  bins: {w_min: 0.0, w_max: 3.0, n: 60}
  omega_star_bandwidth: 0.02
  bandwidth_ref_n: 1000   # h = 0.02 up to N = 1000, then 0.02 sqrt(1000 / N): 0.01 at 4000, 0.005 at 16000
  bootstrap: 200
