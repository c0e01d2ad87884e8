# Speed against error: what each setting costs and how wrong it can be (about an hour on 2 cores).
#   snakemake -j2 --configfile configs/speed_error.yaml
# Writes results/speed_error/: speed_error.csv (one tidy table), packings.csv, figures/.
# The LAMMPS timings need the optional extra: pip install -c requirements.lock -e ".[lammps]".
study: speed_error
# The protocol: the paper's fixed viscous damping, the default's (fricjam.params.PROTOCOL_PRESETS).
# The tables of benchmarks/RESULTS.md §13 were measured before this switch (issue #40), under the
# earlier scaled damping (every damping in the units of the contact at the target pressure).
protocol: {preset: fixed_damping}
speed_error:
  n_discs: 256
  mu: [0.001, 0.3, 1000]
  pressures: [1.0e-5, 1.41e-6]
  seeds: 16
  reference: strict            # the strictest settings: smallest time step and tolerance
  variants:
    strict: {c_dt: 0.1, tol_f: 1.0e-8}
    default: {}                # the packings of the main pipeline
    founding: {c_dt: 0.25}     # the founding session's default
    gamma_g=0.1: {gamma_g: 0.1}
    fire: {integrator: fire}
    tol_f=1e-3: {tol_f: 1.0e-3}
    tol_f=1e-4: {tol_f: 1.0e-4}
    tol_f=1e-5: {tol_f: 1.0e-5}
    tol_f=1e-7: {tol_f: 1.0e-7}
    tol_f=1e-8: {tol_f: 1.0e-8}
    c_dt=0.1: {c_dt: 0.1}
    c_dt=0.15: {c_dt: 0.15}
    c_dt=0.35: {c_dt: 0.35}
    c_dt=0.6: {c_dt: 0.6}      # the largest stable (0.7 never converges)
  defaults_n_discs: 1000       # the default and founding protocols also at the paper's N
  defaults_seeds: 4
  spectrum:                    # one packing per N (mu, p below, seed 0)
    n_discs: [256, 1000, 4000, 16000]
    mu: 0.3
    p: 1.0e-4
    dense_max_n: 4000          # dense eigvalsh beyond needs > 8 GB (N = 16000: 16 GB)
    slice: [2, 4]              # fine count-grid spacing h/2 (the standard) and h/4
    shift_invert: [50, 200]    # K lowest modes
  lammps: true
  lammps_n_discs: [1000, 4000, 16000]
