# Stage 5: one dataset with every packing's classification and the spectra the figures need.
rule dataset:
    input:
        classes=all_classes(),
        modes=all_modes(),
    output:
        f"{OUT}/dataset.nc",
    log:
        f"logs/{OUTRUN}dataset.log",
    benchmark:
        f"logs/timings/{OUTRUN}dataset.tsv"
    params:
        settings=dataset_settings(),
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
