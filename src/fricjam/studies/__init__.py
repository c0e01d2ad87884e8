"""The studies: the numbers of each study, from the stages' files to one result table.

The default study's dataset (dataset, with the law w* = a dz + b of linearity), the approach,
preparation (design, table, findings, scans), intensive, finite-size, creep, robustness,
speed-against-error and laws studies, and the claims ledger (ledger) with its rules (verdicts)
and its doctored networks (counting). Imports the layers below (spectrum, packer, store, law); never a page.
"""
