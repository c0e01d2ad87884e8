# The finite-size study (config study: finite_size, configs/finite_size.yaml): per-N datasets
# of slip spectra and classification in results/finite_size/, and fig5. The packings are the
# shared per-packing files (their paths carry N), so nothing of the default study is touched.
rule dataset_at_n:
    input:
        classes=lambda wc: fs_files("classes", int(wc.N)),
        modes=lambda wc: fs_files("modes", int(wc.N), "slip"),
    output:
        f"{FS_DIR}/N{{N}}/dataset.nc",
    log:
        "logs/finite_size/N{N}/dataset.log",
    benchmark:
        "benchmarks/snakemake/finite_size/N{N}/dataset.tsv"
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


rule fig5:
    input:
        lambda wc: [f"{FS_DIR}/N{n}/dataset.nc" for n in FS["n_discs"]],
    output:
        pdf=report(f"{FS_DIR}/figures/fig5.pdf", caption="../report/fig5.rst", category="Finite size"),
        png=f"{FS_DIR}/figures/fig5.png",
    log:
        "logs/finite_size/fig5.log",
    benchmark:
        "benchmarks/snakemake/finite_size/fig5.tsv"
    params:
        code=figure_hash("fig5"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam figure fig5 --datasets {input} --out {output.pdf} {output.png} 2> {log}"
