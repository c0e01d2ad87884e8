# Stage 4: eigenvalues of D; the lowest eigenvectors only for the packing of fig4.
rule dos:
    input:
        "results/dynmat/{treatment}/N{N}/mu{mu}/p{p}/seed{seed}.nc",
    output:
        "results/modes/{treatment}/N{N}/mu{mu}/p{p}/seed{seed}.nc",
    log:
        "logs/dos/{treatment}/N{N}/mu{mu}/p{p}/seed{seed}.log",
    benchmark:
        "benchmarks/snakemake/dos/{treatment}/N{N}/mu{mu}/p{p}/seed{seed}.tsv"
    params:
        zero_tol=config["dos"]["zero_tol"],
        code=code_hash("dos", "cli_spectrum"),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam dos {input} --zero-tol {params.zero_tol} --out {output} 2> {log}"


rule vectors:
    input:
        "results/dynmat/slip/N{N}/mu{mu}/p{p}/seed{seed}.nc",
    output:
        "results/vectors/slip/N{N}/mu{mu}/p{p}/seed{seed}.nc",
    log:
        "logs/vectors/N{N}/mu{mu}/p{p}/seed{seed}.log",
    benchmark:
        "benchmarks/snakemake/vectors/N{N}/mu{mu}/p{p}/seed{seed}.tsv"
    params:
        k=config["figures"]["fig4"]["vectors"],
        zero_tol=config["dos"]["zero_tol"],
        code=code_hash("dos", "cli_spectrum"),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam dos {input} --vectors {params.k} --zero-tol {params.zero_tol} "
        "--out {output} 2> {log}"
