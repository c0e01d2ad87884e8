# Stage 1: one static packing per (mu, p, seed).
rule pack:
    output:
        f"{TREE}/packings/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    log:
        f"logs/{RUN}pack/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.log",
    benchmark:
        f"logs/timings/{RUN}pack/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.tsv"
    params:
        protocol=protocol_args(),
        version=pack_version(config["protocol"], LAW, get_law(LAW).VERSION),
    threads: pack_threads
    priority: pack_priority
    resources:
        mem_mb=lambda wc: 300 + int(wc.N) // 50,
        runtime=pack_runtime,
        cpus_per_task=lambda wc, threads: threads,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam pack --n {wildcards.N} --mu {wildcards.mu} --p {wildcards.p} "
        "--seed {wildcards.seed} {params.protocol} --threads {threads} --allow-unconverged --out {output} 2> {log}"
