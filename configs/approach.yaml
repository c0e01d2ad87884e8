# The approach to the generalized isostaticity line (the paper's fig1 claim, the ledger's claim
# 1): mean dz with its standard error against p at mu = 0.01, 0.1, 0.3, from p = 1e-4 down to
# 3e-7, N = 256 with 24 seeds (standard error <= 0.02), fits dz = A p^alpha and
# dz = dz0 + A' p^alpha'. Classification only.
#   snakemake -j2 --configfile configs/approach.yaml
# Under the paper's protocol, the default fixed damping (one physical drag at every p); the
# earlier run under the scaled damping is benchmarks/RESULTS.md §11. dz0's 95 % interval is
# about 0.1 wide at this size (RESULTS §37): 0.05 would take about 4x the seeds.
study: approach
protocol: {preset: fixed_damping}
n_discs: 256
mu: [0.01, 0.1, 0.3]
pressures: [1.0e-4, 3.0e-5, 1.0e-5, 3.0e-6, 1.41e-6, 6.0e-7, 3.0e-7]
seeds: 24
