$schema: "https://json-schema.org/draft/2020-12/schema"
description: fricjam study configuration
type: object
additionalProperties: false
required: [n_discs, mu, pressures, seeds, contact, protocol, classify, dos]
properties:
  results_root:
    type: string
    pattern: "^results(/[A-Za-z0-9_.-]+)*$"
    description: "the config's own results folder (default results, the default study's): a config whose files differ from the default's (tests/config.tiny.yaml, configs/quick.yaml, configs/paper.yaml) writes its per-packing tree, dataset, figures and claims page under its own results/NAME, so no two configs overwrite each other"
  study:
    enum: [paper, finite_size, approach, speed_error, preparation, intensive, gentle]
    description: "what snakemake builds: the paper's figures (default), the finite-size study (fig5), dz against p, the speed-against-error report, the preparation study, the intensive study (z and n_m against N per protocol, configs/intensive.yaml), or the gentleness ladder (dz against p per protocol rung with its controls, configs/gentle.yaml)"
  preparation:
    type: object
    additionalProperties: false
    required: [axes]
    description: "the preparation study (configs/preparation.yaml): protocols around the base protocol (fricjam.studies.preparation.protocol_design)"
    properties:
      axes:
        type: object
        description: "protocol parameter (or several joined by +): values, each varied alone from the base protocol; a key that is not a protocol parameter is refused by name"
        additionalProperties: {type: array, minItems: 1, items: {type: number, minimum: 0}}
      extra:
        type: object
        description: "name: protocol overrides, protocols beyond the star design (e.g. two axes at once)"
        additionalProperties: {type: object}
      pressures_of:
        type: object
        description: "protocol name: the pressures it is run at (default: the grid's), for protocols too costly at every p"
        additionalProperties: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
      seeds_of:
        type: object
        description: "protocol name: its seeds at n_discs (default: the grid's seeds), for protocols too costly at every seed"
        additionalProperties: {type: integer, minimum: 1}
      large:
        type: object
        additionalProperties: false
        required: [n_discs, seeds, protocols]
        properties:
          n_discs: {type: integer, minimum: 8}
          seeds: {type: integer, minimum: 1}
          protocols: {type: array, minItems: 1, items: {type: string}}
      sizes:
        type: array
        description: "more box sizes, each with its seeds, for every protocol (or those listed): the intensive study"
        items:
          type: object
          additionalProperties: false
          required: [n_discs, seeds]
          properties:
            n_discs: {type: integer, minimum: 8}
            seeds: {type: integer, minimum: 1}
            protocols: {type: array, minItems: 1, items: {type: string}}
  speed_error:
    type: object
    additionalProperties: false
    required: [n_discs, mu, pressures, seeds, reference, variants, spectrum]
    properties:
      n_discs: {type: integer, minimum: 8}
      mu: {type: array, minItems: 1, items: {type: number, minimum: 0}}
      pressures: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
      seeds: {type: integer, minimum: 2}
      reference: {type: string, description: "the variant errors are measured against"}
      variants:
        type: object
        description: "name: protocol overrides (keys of protocol); 'default' takes the main pipeline's packings"
        additionalProperties: {type: object}
      defaults_n_discs: {type: integer, minimum: 8}
      defaults_seeds: {type: integer, minimum: 2}
      spectrum:
        type: object
        additionalProperties: false
        required: [n_discs, mu, p, dense_max_n, slice, shift_invert]
        properties:
          n_discs: {type: array, items: {type: integer, minimum: 8}}
          mu: {type: number, minimum: 0}
          p: {type: number, exclusiveMinimum: 0}
          dense_max_n: {type: integer}
          slice: {type: array, items: {type: integer, minimum: 1}}
          shift_invert: {type: array, items: {type: integer, minimum: 1}}
      lammps: {type: boolean}
      lammps_n_discs: {type: array, items: {type: integer, minimum: 1000}}
  finite_size:
    type: object
    additionalProperties: false
    required: [n_discs, pooled_discs]
    properties:
      n_discs: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 8}}
      pooled_discs: {type: integer, minimum: 8, description: "seeds per N = max(min_seeds, ceil(pooled_discs / N))"}
      min_seeds: {type: integer, minimum: 2, default: 2, description: "the fewest seeds at any N (the bootstrap needs two)"}
      low_pressure: {type: number, exclusiveMinimum: 0, description: "an extra pressure for the smaller N"}
      low_pressure_max_n: {type: integer, minimum: 8}
      approach_pressures:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        description: "pressures packed and classified without spectra at every mu and N <= low_pressure_max_n, so that each N has enough pressures for dz = dz0 + A p^alpha"
      classify_only:
        type: array
        description: "(N, mu, p) points packed and classified without spectra (z, n_m, dz at a box too large for the slip spectrum); the page reads their classes files"
        items:
          type: object
          additionalProperties: false
          required: [n_discs, mu, p, seeds]
          properties:
            n_discs: {type: integer, minimum: 8}
            mu: {type: number, minimum: 0}
            p: {type: number, exclusiveMinimum: 0}
            seeds: {type: integer, minimum: 2}
      creep:
        type: array
        description: "(mu, p) points whose preparations are rerun with their trace, writing the contact events of the creep (fricjam.studies.creep) per N and seed; the page's creep section reads them"
        items:
          type: object
          additionalProperties: false
          required: [n_discs, mu, p, seeds]
          properties:
            n_discs: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 8}}
            mu: {type: number, minimum: 0}
            p: {type: number, exclusiveMinimum: 0}
            seeds: {type: integer, minimum: 2}
      beyond_grid:
        type: array
        description: "single (N, mu, p) points outside the grid: each a one-point dataset, drawn on fig5 beside (not in) the fit"
        items:
          type: object
          additionalProperties: false
          required: [n_discs, mu, p]
          properties:
            n_discs: {type: integer, minimum: 8}
            mu: {type: number, minimum: 0}
            p: {type: number, exclusiveMinimum: 0}
            seeds: {type: integer, minimum: 2, description: "default max(min_seeds, ceil(pooled_discs / N)); the bootstrap needs two"}
  n_discs: {type: integer, minimum: 8, description: "discs per packing (below 8 the box is smaller than twice the contact range)"}
  mu:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, minimum: 0}
  pressures:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
  seeds: {type: integer, minimum: 1}
  pack_threads: {type: integer, minimum: 1, description: "threads of one packing at N >= PACK_THREADS_FROM_N (rules/resources.smk); a runtime choice, the packing is the same to the bit; default 1"}
  contact:
    type: object
    additionalProperties: false
    properties:
      poisson: {type: number, minimum: 0, maximum: 0.5}
      law: {type: string, description: "the contact law, a name of fricjam.law.LAWS (absent: hertz_mindlin): hertz_mindlin, or linear_spring (Cundall-Strack, constant k_t); another law's files live under results/law-{law}/; a name that is no law is refused by the Snakefile before any job"}
  protocol:
    type: object
    additionalProperties: false
    properties:
      preset: {type: string, description: "a named protocol (fricjam.params.PROTOCOL_PRESETS); its values win over the other protocol keys"}
      integrator: {enum: [damped, fire]}
      gamma_g: {type: number, minimum: 0}
      gamma_n: {type: number, minimum: 0}
      gamma_t: {type: number, minimum: 0}
      barostat_rate: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      barostat_time: {type: number, minimum: 1}
      c_dt: {type: number, exclusiveMinimum: 0, maximum: 0.6}
      phi_init: {type: number, minimum: 0.05, maximum: 0.8}
      tol_p: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      tol_f: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      tol_k: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      max_steps: {type: integer, minimum: 1}
      skin: {type: number, minimum: 0.05, maximum: 1}
      check_every: {type: integer, minimum: 1}
      barostat_time_ref_n: {type: [integer, "null"], minimum: 1, description: "box size N at which tau_p = barostat_time; tau_p grows as (N / barostat_time_ref_n)^(1/2), as the box side; null: barostat_time at every N"}
      damping_p_ref: {type: [number, "null"], exclusiveMinimum: 0, description: "pressure whose contact sets the units of gamma_g, gamma_n and gamma_t (one physical damping at every p, model §3); null: the target pressure"}
      dashpot_update: {enum: [explicit, pairwise], description: "how contact dashpots (gamma_n, gamma_t > 0) are integrated: pairwise, an exact relaxation of each contact's relative velocity in a substep (no limit on dt), or explicit, as forces of the step (dt capped); no effect without dashpots (model §3)"}
  classify:
    type: object
    additionalProperties: false
    properties:
      eps_m: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      eps_f: {type: number, minimum: 0, exclusiveMaximum: 1, description: "a contact with f_n < eps_f <f_n> (mean over every contact of the packing) is no contact; 0 keeps every overlap"}
      rattler_rule: {enum: [degree, stability], description: "rattlers: fewer than 2 contacts (degree, model §4) or fewer than 3 constraints, mobilized 1, sticking 2 (stability)"}
  dos:
    type: object
    additionalProperties: false
    required: [zero_tol, bins, omega_star_bandwidth, bootstrap]
    properties:
      method: {enum: [dense, slice, auto], description: "eigvalsh, spectrum slicing, or by size (fricjam.spectrum.eigen.AUTO_SLICE_DOF)"}
      zero_tol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.001}
      bins:
        type: object
        additionalProperties: false
        required: [w_min, w_max, n]
        properties:
          w_min: {type: number, minimum: 0}
          w_max: {type: number, exclusiveMinimum: 0}
          n: {type: integer, minimum: 2}
      omega_star_bandwidth: {type: number, exclusiveMinimum: 0}
      bandwidth_ref_n:
        type: integer
        minimum: 1
        description: "above this N the bandwidth shrinks with the box, h sqrt(bandwidth_ref_n / N) (fricjam.spectrum.dos.bandwidth_at); absent: the same h at every N"
      bootstrap: {type: integer, minimum: 0}
  figures:
    description: "figure choices; fig3c_mu, fig3d_mu and fig4.mu default to the grid value nearest the paper's (0.3, 0.001, 0.001)"
    type: object
    additionalProperties: false
    properties:
      fig3c_mu: {type: number, minimum: 0}
      fig3d_mu: {type: number, minimum: 0}
      soft_scale: {type: number, exclusiveMinimum: 0}
      fig4:
        type: object
        additionalProperties: false
        properties:
          mu: {type: number, minimum: 0}
          seed: {type: integer, minimum: 0}
          vectors: {type: integer, minimum: 1}
