# Speed against error (config study: speed_error, configs/speed_error.yaml): protocol
# variants of the packer, the eigen-methods of the spectrum, w*'s interval against the seeds,
# LAMMPS beside fricjam, collected into results/speed_error/ (a tidy table and figures).
rule se_pack:
    output:
        packing=f"{SE_DIR}/packings/{{variant}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
        classes=f"{SE_DIR}/classes/{{variant}}/N{{N}}/mu{{mu}}/p{{p}}/seed{{seed}}.nc",
    log:
        "logs/speed_error/pack/{variant}/N{N}/mu{mu}/p{p}/seed{seed}.log",
    benchmark:
        "logs/timings/speed_error/pack/{variant}/N{N}/mu{mu}/p{p}/seed{seed}.tsv"
    params:
        protocol=lambda wc: protocol_args(SE["variants"][wc.variant]),
        eps_m=config["classify"]["eps_m"],
        eps_f=config["classify"].get("eps_f", 0.0),
        rule=config["classify"].get("rattler_rule", "degree"),
        version=lambda wc: (pack_version({**config["protocol"], **SE["variants"][wc.variant]}), STAGES["classify"]),
    threads: 1
    priority: pack_priority
    resources:
        mem_mb=lambda wc: 300 + int(wc.N) // 50,
        runtime=lambda wc: 5 * pack_runtime(wc),
        cpus_per_task=1,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam pack --n {wildcards.N} --mu {wildcards.mu} --p {wildcards.p} "
        "--seed {wildcards.seed} {params.protocol} --allow-unconverged --out {output.packing} 2> {log} && "
        "python -m fricjam classify {output.packing} --eps-m {params.eps_m} --eps-f {params.eps_f} "
        "--rattler-rule {params.rule} --allow-unconverged "
        "--out {output.classes} 2>> {log}"


rule se_packer:
    input:
        packings=se_packings(),
        classes=se_classes(),
    output:
        f"{SE_DIR}/packer.json",
    log:
        "logs/speed_error/packer.log",
    benchmark:
        "logs/timings/speed_error/packer.tsv"
    params:
        settings=json.dumps(SE.get("variants", {})),
        reference=SE.get("reference", "strict"),
        version=STAGES["speed_error"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam speed-error packer --packings {input.packings} --settings '{params.settings}' "
        "--reference {params.reference} --out {output} 2> {log}"


rule se_spectrum:
    input:
        lambda wc: point("dynmat", fnum(SE["spectrum"]["mu"]), fnum(SE["spectrum"]["p"]), 0, "slip",
                         n=int(wc.N)),
    output:
        f"{SE_DIR}/spectrum/{{method}}-{{setting}}/N{{N}}.json",
    log:
        "logs/speed_error/spectrum/{method}-{setting}/N{N}.log",
    benchmark:
        "logs/timings/speed_error/spectrum/{method}-{setting}/N{N}.tsv"
    params:
        spectrum=lambda wc: f"--bins {config['dos']['bins']['w_min']},{config['dos']['bins']['w_max']},"
        f"{config['dos']['bins']['n']} --bandwidth {config['dos']['omega_star_bandwidth']}",
        version=(STAGES["speed_error"], STAGES["dos"]),
    threads: 1
    resources:
        mem_mb=lambda wc: 300 + (2 * 8 * (3 * int(wc.N)) ** 2 // 10**6 if wc.method == "dense" else int(wc.N) // 10),
        runtime=lambda wc: 30,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam speed-error spectrum {input} --method {wildcards.method} "
        "--setting {wildcards.setting} {params.spectrum} --out {output} 2> {log}"


rule se_bootstrap:
    input:
        se_bootstrap_modes(),
    output:
        f"{SE_DIR}/bootstrap.json",
    log:
        "logs/speed_error/bootstrap.log",
    benchmark:
        "logs/timings/speed_error/bootstrap.tsv"
    params:
        spectrum=f"--bins {config['dos']['bins']['w_min']},{config['dos']['bins']['w_max']},"
        f"{config['dos']['bins']['n']} --bandwidth {config['dos']['omega_star_bandwidth']}",
        version=(STAGES["speed_error"], STAGES["dos"]),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam speed-error bootstrap --modes {input} {params.spectrum} --out {output} 2> {log}"


rule se_lammps:
    output:
        f"{SE_DIR}/lammps.json",
    log:
        "logs/speed_error/lammps.log",
    benchmark:
        "logs/timings/speed_error/lammps.tsv"
    params:
        n=" ".join(str(n) for n in SE.get("lammps_n_discs", [1000, 4000, 16000])),
        version=STAGES["lammps"],
    threads: workflow.cores  # alone on the machine: the timings are side by side, not shared
    resources:
        mem_mb=2000,
        runtime=60,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam speed-error lammps --n {params.n} --repeats 5 --out {output} 2> {log}"


rule se_report:
    input:
        packer=f"{SE_DIR}/packer.json",
        spectrum=se_spectrum_rows(),
        bootstrap=f"{SE_DIR}/bootstrap.json",
        lammps=[f"{SE_DIR}/lammps.json"] if SE.get("lammps") else [],
    output:
        table=report(f"{SE_DIR}/speed_error.csv", caption="../report/speed_error.rst", category="Speed against error"),
        packings=f"{SE_DIR}/packings.csv",
        figures=[report(f, caption="../report/speed_error.rst", category="Speed against error")
                 for f in se_figures()],
    log:
        "logs/speed_error/report.log",
    benchmark:
        "logs/timings/speed_error/report.tsv"
    params:
        lammps=lambda wc, input: f"--lammps {input.lammps[0]}" if input.lammps else "",
        bins=f"{config['dos']['bins']['w_min']},{config['dos']['bins']['w_max']},{config['dos']['bins']['n']}",
        outdir=lambda wc, output: os.path.dirname(output.table),
        version=STAGES["speed_error"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam speed-error report --packer {input.packer} --spectrum {input.spectrum} "
        "--bootstrap {input.bootstrap} {params.lammps} --bins {params.bins} --outdir {params.outdir} 2> {log}"
