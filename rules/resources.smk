# Resources of each job, sized from measurements (benchmarks/RESULTS.md, "Cluster resources"):
# a job's runtime and memory as functions of N and p, and the priority that starts long
# packings first. The spectrum method follows fricjam.spectrum.eigen's auto rule.
from fricjam.spectrum.eigen import AUTO_SLICE_DOF

# Median steps of a preparation at the default protocol: 7.5e5 (N/1000)^0.72 (p/1.41e-6)^-0.70
# (fit to N = 256 / 1000 / 4000 and p = 1e-5 / 1.41e-6, 4-16 seeds); the slowest of 48
# packings took 4.7x the median, so a job asks for 6x the median time and 2 minutes more.
STEP_SECONDS_PER_DISC = 4.5e-8  # one step, per disc, two packings sharing a 2-core node


def median_steps(n, p):
    return 7.5e5 * (n / 1000.0) ** 0.72 * (p / 1.41e-6) ** -0.70


def pack_runtime(wildcards):
    """Minutes a packing may take: 6 x the median preparation time + 2."""
    n, p = int(wildcards.N), float(wildcards.p)
    return int(6 * median_steps(n, p) * n * STEP_SECONDS_PER_DISC / 60) + 2


# Threads of one packing (fricjam pack --threads: the same packing to the bit for any count).
# benchmarks/bench_threads.py here (2 cores, benchmarks/RESULTS.md §22.5): 2 threads are
# slower than 1 at N = 1000 (x0.74) and faster from N = 4000 (x1.08, x1.37 at 16000, x1.53 at
# 64000). Threads only pay when cores would otherwise idle (one large packing, a cluster
# node): with more packings than cores, one thread each keeps every core busy at full
# efficiency, hence the default of 1 (--config pack_threads=2 or more for the large ones).
PACK_THREADS_FROM_N = 4000


def pack_threads(wildcards):
    """Threads of one pack job: 1 below PACK_THREADS_FROM_N, else config pack_threads."""
    return 1 if int(wildcards.N) < PACK_THREADS_FROM_N else int(config.get("pack_threads", 1))


def pack_priority(wildcards):
    """Long packings first (small p, large N), so that the last ones to finish are short."""
    return int(10 * -math.log10(float(wildcards.p)) + 10 * math.log10(int(wildcards.N)))


# The per-packing chain (classify, dynmat, dos) runs as soon as its input is there, before any
# packing still waiting: so few of its jobs are ever ready at once, and Snakemake's main process,
# which sizes every input of every ready job at each scheduling round, stays light
# (benchmarks/RESULTS.md §23). Above every pack_priority (at most 10 (6 + 5) = 110).
CHAIN_PRIORITY = 1000


DOF_PER_DISC = 2.8  # x, y, theta of the non-rattlers: about 2.8 per disc at N = 1000


def spectrum_method(n):
    """The method `fricjam dos --method auto` takes (fricjam.spectrum.eigen.AUTO_SLICE_DOF = 3000 dof, at
    ~2.8 dof per disc), or the configured one."""
    m = config["dos"].get("method", "auto")
    return m if m != "auto" else ("slice" if DOF_PER_DISC * n > AUTO_SLICE_DOF else "dense")


def dos_runtime(wildcards):
    """Minutes of one spectrum: dense eigvalsh grows as n^3 (2-3 s at N = 1000), slicing as
    about n^1.3 times the number of counts (40 s for 160 counts at N = 16000); 4x that and 2
    minutes more."""
    n = int(wildcards.N)
    if spectrum_method(n) == "dense":
        s = 3.0 * (n / 1000.0) ** 3
    else:
        b = config["dos"]["bins"]
        edges = np.linspace(b["w_min"], b["w_max"], b["n"] + 1)  # as fricjam dos --bins makes them
        s = 40.0 * (n / 16000.0) ** 1.3 * len(count_grid(edges, bandwidth(n))) / 160.0
    return int(4 * s / 60) + 2


def dos_mem_mb(wildcards):
    """Memory of one spectrum: two dense copies of D (8 (3n)^2 bytes each), or the sparse
    factorisation (about 60 kB a disc at N = 16000), plus 300 MB for the interpreter."""
    n = int(wildcards.N)
    if spectrum_method(n) == "dense":
        return int(300 + 2 * 8 * (3 * n) ** 2 / 1e6)
    return int(300 + 0.06 * n)
