# The ledger of the paper's claims (fricjam.studies.ledger, its page fricjam.pages.claims): the default study's dataset and per-packing
# files, plus what the claims measure beyond the figures, at the smallest p only: the
# frictionless treatment's spectra (claims 6, 7, 10) and the lowest eigenvectors of every
# packing (claims 9, 11). Other studies' result files are read where they exist (the page
# names each one and says "not tested here" for a study that has not run).
rule claims:
    input:
        **claims_inputs(),
    output:
        f"{RESULTS}/claims/claims.md",
    log:
        f"logs/{OUTRUN}claims.log",
    benchmark:
        f"logs/timings/{OUTRUN}claims.tsv"
    params:
        version=STAGES["claims"],
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    conda:
        "../envs/fricjam.yaml"
    shell:
        f"python -m fricjam report claims --file {RESULTS} --out {{output}} 2> {{log}}"
