# fricjam study configuration (science settings only; runtime settings: profiles/default).
# Validated against schemas/config.schema.yaml before any job runs.

# --- the grid ---------------------------------------------------------------------------
N: 128                     # discs per packing (paper: 1000; see configs/paper.yaml)
mu: [0.001, 0.01, 0.1, 0.3, 1, 10, 1000]   # friction coefficients (paper's range)
p: [1.41e-6, 1.0e-5, 1.0e-4, 1.0e-3]       # target pressures (units of k_n0)
seeds: 3                   # packings per (mu, p): seeds 0 .. seeds-1

# --- contact law (SPEC 2) ---------------------------------------------------------------
contact:
  poisson: 0.5             # Poisson ratio nu; Mindlin k_t/k_n = 2(1-nu)/(2-nu) = 2/3

# --- preparation protocol (SPEC 3); same defaults as fricjam.params.PROTOCOL_DEFAULTS ---
protocol:
  integrator: damped       # damped (MD with drag, the faithful default) or fire (FIRE, no drag)
  gamma_g: 0.3             # viscous drag on translations and rotations [1/tau_c]
  gamma_n: 0.0             # normal contact dashpot [sqrt(m_min k_n(delta_p))]
  gamma_t: 0.0             # tangential contact dashpot [sqrt(m_min k_n(delta_p))]
  barostat_rate: 1.0e-3    # largest box strain rate, fluid compression [1/tau_c]
  barostat_time: 10.0      # relaxation time of the pressure near the target [tau_c]
  c_dt: 0.25               # time step dt = c_dt tau_c (z, n_m converged in dt for 0.1-0.25)
  phi_init: 0.5            # initial packing fraction
  tol_p: 1.0e-3            # |p - p_target| / p_target
  tol_f: 1.0e-6            # max |F_i|, |tau_i|/R_i in units of <f_n>
  tol_k: 1.0e-10           # kinetic energy per non-rattler in units of <f_n><delta>
  max_steps: 20000000      # a packing that needs more is kept, flagged unconverged
  skin: 0.3                # neighbour-list skin [mean diameters]
  check_every: 500         # steps between convergence checks

# --- classification (SPEC 4) ------------------------------------------------------------
classify:
  eps_m: 1.0e-6            # fully mobilized if |f_t| / (mu f_n) >= 1 - eps_m

# --- spectrum (SPEC 5-6) ----------------------------------------------------------------
dos:
  zero_tol: 1.0e-9         # |omega^2| <= zero_tol * max omega^2 is a zero mode
  bins: {w_min: 0.0, w_max: 3.0, n: 60}    # shared DOS bin grid in w = omega / p^(1/6)
  omega_star_bandwidth: 0.05  # Gaussian smoothing width of the integrated DOS (in w)
  bootstrap: 200           # bootstrap resamples over seeds for omega* intervals

# --- figures (SPEC 7) -------------------------------------------------------------------
figures:
  fig3c_mu: 0.3            # mu of fig3c (slip DOS at all p); must be in the grid
  fig3d_mu: 0.001          # mu of fig3d (soft DOS at all p); must be in the grid
  soft_scale: 0.04         # s of fig3d: k_t = s^2 k_n
  fig4: {mu: 0.001, seed: 0, vectors: 4}   # the packing of fig4 (at the smallest p)
