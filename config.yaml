# fricjam study configuration (science settings only; runtime settings: profiles/default).
# Validated against schemas/config.schema.yaml before any job runs.

# --- the grid (each key can be set from the command line, e.g.
#     snakemake -j2 --config n_discs=256 'mu=[0.1,1]' 'pressures=[1e-4]' seeds=1) ---------
n_discs: 1000              # discs per packing (the paper's N; configs/quick.yaml: 128)
mu: [0.001, 0.01, 0.1, 0.3, 1, 10, 1000]   # friction coefficients (paper's range)
pressures: [1.41e-6, 1.0e-5, 1.0e-4, 2.4e-4, 1.0e-3]  # target pressures p (units of k_n0); 2.4e-4: the paper's bimodal example
seeds: 6                   # packings per (mu, p): seeds 0 .. seeds-1 (>= 6: the two-mode test of n_m)

# --- contact law (model §2) ---------------------------------------------------------------
contact:
  poisson: 0.5             # Poisson ratio nu; Mindlin k_t/k_n = 2(1-nu)/(2-nu) = 2/3

# --- preparation protocol (model §3); same defaults as fricjam.params.PROTOCOL_DEFAULTS ---
protocol:
  integrator: damped       # damped (MD with drag, the faithful default) or fire (FIRE, no drag)
  gamma_g: 0.05            # viscous drag on translations and rotations [1/tau_c at damping_p_ref]
  gamma_n: 0.0             # normal contact dashpot [sqrt(m_min k_n(delta)) at damping_p_ref]
  gamma_t: 0.0             # tangential contact dashpot [sqrt(m_min k_n(delta)) at damping_p_ref]
  barostat_rate: 1.0e-3    # largest box strain rate, fluid compression [1/tau_c]
  barostat_time: 10.0      # relaxation time of the pressure near the target [tau_c]
  c_dt: 0.5                # time step dt = c_dt tau_c (z, n_m, dz as at 0.25: benchmarks/RESULTS.md; max 0.6)
  phi_init: 0.5            # initial packing fraction
  tol_p: 1.0e-3            # |p - p_target| / p_target
  tol_f: 1.0e-6            # max |F_i|, |tau_i|/R_i in units of <f_n>
  tol_k: 1.0e-10           # kinetic energy per non-rattler in units of <f_n><delta>
  max_steps: 20000000      # a packing that needs more is kept, flagged unconverged
  skin: 0.3                # neighbour-list skin [mean diameters]
  check_every: 500         # steps between convergence checks
  # The damping's units: those of the contact at this pressure, so one physical damping at
  # every p (the paper's "fixed viscous damping", preset fixed_damping; gamma_g chosen from a
  # scan at mu = 0.001, p = 2.4e-4, benchmarks/RESULTS.md §26); null: the target pressure, the
  # same reduced protocol at every p (preset scaled_damping, gamma_g 0.3, the earlier default).
  damping_p_ref: 2.4e-4
  barostat_time_ref_n: null  # N at which tau_p = barostat_time (null: at every N); set: tau_p ~ L (issue #29)
  dashpot_update: pairwise # dashpots (gamma_n, gamma_t > 0): pairwise exact substep, or explicit (dt capped); model §3

# --- classification (model §4) ------------------------------------------------------------
classify:
  eps_m: 1.0e-6            # fully mobilized if |f_t| / (mu f_n) >= 1 - eps_m
  eps_f: 1.0e-5            # a contact with f_n < eps_f <f_n> is no contact: 10 x tol_f (README "Model"); 0 keeps every overlap
  rattler_rule: degree     # rattlers: degree (< 2 contacts) or stability (< 3 constraints)

# --- spectrum (model §5-§6) ----------------------------------------------------------------
dos:
  method: auto             # dense (eigvalsh), slice (inertia counts, large N) or auto (by size)
  zero_tol: 1.0e-9         # |omega^2| <= zero_tol * max omega^2 is a zero mode
  bins: {w_min: 0.0, w_max: 3.0, n: 60}    # shared DOS bin grid in w = omega / p^(1/6)
  omega_star_bandwidth: 0.02  # Gaussian smoothing width of the integrated DOS (in w); 3000 modes a packing at N = 1000
  bootstrap: 200           # bootstrap resamples over seeds for omega* intervals

# --- figures (model §7) -------------------------------------------------------------------
# fig3c's mu, fig3d's mu and fig4's mu default to the grid value nearest the paper's choice
# (0.3, 0.001, 0.001; nearest in log10 mu), written on the figure; a value set here (or with
# --config 'figures={fig3c_mu: 0.1}') must lie in the grid.
figures:
  soft_scale: 0.04         # s of fig3d: k_t = s^2 k_n
  fig4: {seed: 0, vectors: 6}   # fig4's packing (at the smallest p) and how many lowest modes to choose from
