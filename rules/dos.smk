# Stage 4: the integrated DOS of D (dense or slicing, config dos.method); the lowest
# eigenvectors only for the packing of fig4.
rule dos:
    input:
        f"{TREE}/dynmat/{{treatment}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    output:
        f"{TREE}/modes/{{treatment}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    log:
        f"logs/{RUN}dos/{{treatment}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.log",
    benchmark:
        f"logs/timings/{RUN}dos/{{treatment}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.tsv"
    params:
        spectrum=spectrum_args,
        version=STAGES["dos"],
    threads: 1
    priority: CHAIN_PRIORITY
    resources:
        mem_mb=dos_mem_mb,
        runtime=dos_runtime,
        cpus_per_task=1,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam dos {input} {params.spectrum} --out {output} 2> {log}"


rule vectors:
    input:
        f"{TREE}/dynmat/slip/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    output:
        f"{TREE}/vectors/slip/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    log:
        f"logs/{RUN}vectors/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.log",
    benchmark:
        f"logs/timings/{RUN}vectors/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.tsv"
    params:
        k=FIGC["fig4"]["vectors"],
        spectrum=spectrum_args,
        version=STAGES["dos"],
    threads: 1
    resources:
        mem_mb=dos_mem_mb,
        runtime=dos_runtime,
        cpus_per_task=1,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam dos {input} --vectors {params.k} {params.spectrum} "
        "--out {output} 2> {log}"
