# Stage 2: rattlers, z, mobilization, n_m, dz of each packing.
rule classify:
    input:
        f"{TREE}/packings/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    output:
        f"{TREE}/classes/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    log:
        f"logs/{RUN}classify/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.log",
    benchmark:
        f"logs/timings/{RUN}classify/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.tsv"
    params:
        eps_m=config["classify"]["eps_m"],
        eps_f=config["classify"].get("eps_f", 0.0),
        rule=config["classify"].get("rattler_rule", "degree"),
        version=STAGES["classify"],
    threads: 1
    priority: CHAIN_PRIORITY
    resources:
        mem_mb=1000,  # 0.3 s and 150 MB at N = 1000; a few seconds at N = 64000
        runtime=5,
        cpus_per_task=1,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam classify {input} --eps-m {params.eps_m} --eps-f {params.eps_f} "
        "--rattler-rule {params.rule} --allow-unconverged "
        "--out {output} 2> {log}"
