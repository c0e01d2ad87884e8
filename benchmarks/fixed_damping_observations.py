"""The paper's three observations of fig 1 for the protocols of a protocol scan (issue #27).

Reads the JSON-lines records of benchmarks/protocol_scan.py (one per packing), builds the
preparation study's table from them (fricjam.studies.scans.scan_table, fricjam.studies.preparation.preparation_table: means, SE, the
two-mode test of n_m) and prints the preparation page's observation section
(fricjam.pages.report.observations_section): the approach to the line, the change of n_m with p
with its bimodal points, and d n_m / d log10 gamma_g between protocols that differ only in
the drag. Records classified with another contact rule than --eps-f are refused.

    python benchmarks/fixed_damping_observations.py data/scans/fixed_damping_scan_N256.jsonl \\
        data/scans/fixed_damping_scan_N1000.jsonl
"""
import argparse
from pathlib import Path

from fricjam.studies.scans import scan_table
from fricjam.pages.report import observations_section
from fricjam.studies.preparation_findings import observation_numbers


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("records", nargs="+")
    ap.add_argument("--eps-f", dest="eps_f", type=float, default=1e-5)
    ap.add_argument("--out", default=None, help="also write the section here (markdown)")
    a = ap.parse_args()
    ds = scan_table(a.records, a.eps_f)
    text = "\n".join(observations_section(observation_numbers(ds))) + "\n"
    print(text)
    if a.out:
        Path(a.out).write_text(text)


if __name__ == "__main__":
    main()
