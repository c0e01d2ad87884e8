# The finite-size study (config study: finite_size, configs/finite_size.yaml): per-N datasets
# of slip spectra and classification in results/finite_size/, a one-point dataset for each point
# beyond the grid (finite_size.beyond_grid), and fig5. The packings are the shared per-packing
# files (their paths carry N), so nothing of the default study is touched.
rule dataset_at_n:
    input:
        classes=lambda wc: fs_files("classes", int(wc.N)),
        modes=lambda wc: fs_files("modes", int(wc.N), "slip"),
    output:
        f"{FS_DIR}/N{{N}}/dataset.nc",
    log:
        "logs/finite_size/N{N}/dataset.log",
    benchmark:
        "logs/timings/finite_size/N{N}/dataset.tsv"
    params:
        settings=lambda wc: fs_settings(int(wc.N)),
        version=STAGES["dataset"],
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam dataset --classes {input.classes} --modes {input.modes} "
        "--settings '{params.settings}' --out {output} 2> {log}"


rule dataset_beyond_grid:
    input:
        classes=lambda wc: fs_beyond_files("classes", int(wc.N), wc.mu, wc.p),
        modes=lambda wc: fs_beyond_files("modes", int(wc.N), wc.mu, wc.p, "slip"),
    output:
        f"{FS_DIR}/beyond/N{{N}}/mu{{mu}}/p{{p}}/dataset.nc",
    log:
        "logs/finite_size/beyond/N{N}/mu{mu}/p{p}/dataset.log",
    benchmark:
        "logs/timings/finite_size/beyond/N{N}/mu{mu}/p{p}/dataset.tsv"
    params:
        settings=lambda wc: fs_beyond_settings(int(wc.N), wc.mu, wc.p),
        version=STAGES["dataset"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam dataset --classes {input.classes} --modes {input.modes} "
        "--settings '{params.settings}' --out {output} 2> {log}"


rule fig5:
    input:
        datasets=lambda wc: [f"{FS_DIR}/N{n}/dataset.nc" for n in FS["n_discs"]],
        beyond=lambda wc: [fs_beyond_dataset(*k) for k in fs_beyond()],
    output:
        pdf=report(f"{FS_DIR}/figures/fig5.pdf", caption="../report/fig5.rst", category="Finite size"),
        png=f"{FS_DIR}/figures/fig5.png",
    log:
        "logs/finite_size/fig5.log",
    benchmark:
        "logs/timings/finite_size/fig5.tsv"
    params:
        code=figure_hash("fig5", "studies/finite_size.py", "studies/linearity.py"),  # its fit and the points' reading
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam figure fig5 --datasets {input.datasets} --beyond {input.beyond} "
        "--out {output.pdf} {output.png} 2> {log}"


rule fig1_sizes:
    input:
        datasets=lambda wc: [f"{FS_DIR}/N{n}/dataset.nc" for n in FS["n_discs"]],
        classes=lambda wc: fs_classify_only(),
    output:
        pdf=report(f"{FS_DIR}/figures/fig1_sizes.pdf", caption="../report/fig1_sizes.rst", category="Finite size"),
        png=f"{FS_DIR}/figures/fig1_sizes.png",
    log:
        "logs/finite_size/fig1_sizes.log",
    benchmark:
        "logs/timings/finite_size/fig1_sizes.tsv"
    params:
        code=figure_hash("fig1_sizes", "studies/finite_size.py", "studies/intensive.py"),  # the laws behind its stars
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam figure fig1_sizes --datasets {input.datasets} --extra-classes {input.classes} "
        "--out {output.pdf} {output.png} 2> {log}"


# Step 6 of issue #40: what moves n_m during the creep. The preparation of one packing rerun
# with its trace (the same packing as the pack stage's, which it does not touch), writing the
# contact events at the target pressure as one JSON record.
rule creep_events:
    output:
        f"{FS_DIR}/creep/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.json",
    log:
        "logs/finite_size/creep/N{N}/mu{mu}/p{p}/seed{seed}.log",
    benchmark:
        "logs/timings/finite_size/creep/N{N}/mu{mu}/p{p}/seed{seed}.tsv"
    params:
        protocol=protocol_args(),
        version=pack_version(config["protocol"]),
    threads: 1
    resources:
        mem_mb=lambda wc: 300 + int(wc.N) // 50,
        runtime=pack_runtime,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam creep --n {wildcards.N} --mu {wildcards.mu} --p {wildcards.p} "
        "--seed {wildcards.seed} {params.protocol} --out {output} 2> {log}"
