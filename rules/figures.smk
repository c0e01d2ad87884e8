# Stage 6: the paper's figures, each from only what it shows (model §7).
from shlex import quote

FIG_ARGS = {
    "fig1": "",
    "fig2a": "",
    "fig3a": "",
    "fig3b": "",
    "fig3c": f"--mu {FIGC['fig3c_mu']} --choice {quote(FIGC['notes']['fig3c_mu'])}",
    "fig3d": f"--mu {FIGC['fig3d_mu']} --soft-scale {FIGC['soft_scale']} "
    f"--choice {quote(FIGC['notes']['fig3d_mu'])}",
}
FIG4 = FIGC["fig4"]


rule figure_from_dataset:
    input:
        f"{OUT}/dataset.nc",
    output:
        pdf=report(f"{OUT}/figures/{{fig}}.pdf", caption="../report/figure_from_dataset.rst", category="Figures"),
        png=f"{OUT}/figures/{{fig}}.png",
    wildcard_constraints:
        fig="fig1|fig2a|fig3a|fig3b|fig3c|fig3d",
    log:
        f"logs/{OUTRUN}figures/{{fig}}.log",
    benchmark:
        f"logs/timings/{OUTRUN}figures/{{fig}}.tsv"
    params:
        extra=lambda wc: FIG_ARGS[wc.fig],
        code=lambda wc: figure_hash(wc.fig),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam figure {wildcards.fig} --dataset {input} {params.extra} "
        "--out {output.pdf} {output.png} 2> {log}"


rule figure_sketch:
    output:
        pdf=report(f"{OUT}/figures/fig2b.pdf", caption="../report/fig2b.rst", category="Figures"),
        png=f"{OUT}/figures/fig2b.png",
    log:
        f"logs/{OUTRUN}figures/fig2b.log",
    benchmark:
        f"logs/timings/{OUTRUN}figures/fig2b.tsv"
    params:
        code=figure_hash("fig2b"),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam figure fig2b --out {output.pdf} {output.png} 2> {log}"


rule figure_mode:
    input:
        packing=point("packings", fnum(FIG4["mu"]), P_MIN, FIG4["seed"]),
        classes=point("classes", fnum(FIG4["mu"]), P_MIN, FIG4["seed"]),
        modes=point("vectors", fnum(FIG4["mu"]), P_MIN, FIG4["seed"], "slip"),
    output:
        pdf=report(f"{OUT}/figures/fig4.pdf", caption="../report/fig4.rst", category="Figures"),
        png=f"{OUT}/figures/fig4.png",
    log:
        f"logs/{OUTRUN}figures/fig4.log",
    benchmark:
        f"logs/timings/{OUTRUN}figures/fig4.tsv"
    params:
        code=figure_hash("fig4"),
        choice=quote(FIGC["notes"]["fig4_mu"]),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam figure fig4 --packing {input.packing} --classes {input.classes} "
        "--modes {input.modes} --choice {params.choice} --out {output.pdf} {output.png} 2> {log}"
