# The preparation study (config study: preparation, configs/preparation.yaml; and the intensive
# study, config study: intensive, the same design over box sizes into results/intensive/): the protocol's
# damping and compression as axes (fricjam.studies.preparation_design.protocol_design: each axis varied
# alone from the base protocol), every packing classified with the study's contact rule, one
# table results/preparation/preparation.nc over (protocol, N, mu, p, seed) with the protocol
# values as coordinates, and its figures. The base protocol's packings are the shared
# per-packing files (results/packings/, the same files the approach study uses at N = 256);
# the others live under results/preparation/. Nothing of the default dataset is touched.
rule prep_pack:
    output:
        packing=f"{PREP_DIR}/packings/{{variant}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
        classes=f"{PREP_DIR}/classes/{{variant}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    log:
        f"logs/{PREP_STUDY}/pack/{{variant}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.log",
    benchmark:
        f"logs/timings/{PREP_STUDY}/pack/{{variant}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.tsv"
    params:
        protocol=lambda wc: protocol_args(PROTOCOLS[wc.variant]),
        eps_m=config["classify"]["eps_m"],
        eps_f=config["classify"].get("eps_f", 0.0),
        rule=config["classify"].get("rattler_rule", "degree"),
        version=lambda wc: (pack_version(protocol_values(config["protocol"], PROTOCOLS[wc.variant])),
                            STAGES["classify"]),
    threads: 1
    priority: pack_priority
    resources:
        mem_mb=lambda wc: 300 + int(wc.N) // 50,
        runtime=lambda wc: 20 * pack_runtime(wc),  # strong drag and dashpots: up to 10x the steps
        cpus_per_task=1,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam pack --n {wildcards.N} --mu {wildcards.mu} --p {wildcards.p} "
        "--seed {wildcards.seed} {params.protocol} --allow-unconverged --out {output.packing} 2> {log} && "
        "python -m fricjam classify {output.packing} --eps-m {params.eps_m} --eps-f {params.eps_f} "
        "--rattler-rule {params.rule} --allow-unconverged "
        "--out {output.classes} 2>> {log}"


rule preparation_table:
    input:
        classes=prep_files("classes"),
        packings=prep_files("packings"),
    output:
        PREP_TABLE,
    log:
        f"logs/{PREP_STUDY}/table.log",
    benchmark:
        f"logs/timings/{PREP_STUDY}/table.tsv"
    params:
        settings=json.dumps(PREP_SETTINGS),
        root=lambda wc, output: os.path.dirname(output[0]),  # results/preparation
        version=STAGES["preparation"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam preparation --settings '{params.settings}' --root {params.root} "
        "--out {output} 2> {log}"


rule prep_figure:
    input:
        PREP_TABLE,
    output:
        pdf=report(f"{PREP_DIR}/figures/{{fig}}.pdf", caption="../report/{fig}.rst",
                   category="Preparation"),
        png=f"{PREP_DIR}/figures/{{fig}}.png",
    log:
        f"logs/{PREP_STUDY}/{{fig}}.log",
    benchmark:
        f"logs/timings/{PREP_STUDY}/{{fig}}.tsv"
    wildcard_constraints:
        fig="|".join(PREP_FIGS) or "(?!)",  # a study with no table figures (gentle) matches none
    params:
        code=lambda wc: figure_hash(wc.fig),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam figure {wildcards.fig} --dataset {input} --out {output.pdf} {output.png} 2> {log}"
