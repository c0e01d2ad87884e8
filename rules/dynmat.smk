# Stage 3: the mass-weighted dynamical matrix of a packing for one k_t treatment, with the
# rattlers and mobilized contacts of its classes file (one classification for both).
rule dynmat:
    input:
        packing=f"{TREE}/packings/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
        classes=f"{TREE}/classes/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    output:
        f"{TREE}/dynmat/{{treatment}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    log:
        f"logs/{RUN}dynmat/{{treatment}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.log",
    benchmark:
        f"logs/timings/{RUN}dynmat/{{treatment}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.tsv"
    params:
        eps_m=config["classify"]["eps_m"],
        soft=FIGC["soft_scale"],
        version=STAGES["dynmat"],
    threads: 1
    priority: CHAIN_PRIORITY
    resources:
        mem_mb=2000,  # 0.3 s at N = 1000; the COO assembly of N = 64000 needs about 1 GB
        runtime=10,
        cpus_per_task=1,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam dynmat {input.packing} --classes {input.classes} --treatment {wildcards.treatment} "
        "--soft-scale {params.soft} --eps-m {params.eps_m} --allow-unconverged "
        "--out {output} 2> {log}"
