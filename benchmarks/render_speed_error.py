"""Render the speed_error study's tidy table (results/speed_error/speed_error.csv) as Markdown,
so that RESULTS.md quotes the generated numbers instead of hand-copied ones.

    python benchmarks/render_speed_error.py results/speed_error/speed_error.csv            # print
    python benchmarks/render_speed_error.py results/speed_error/speed_error.csv \
        --splice benchmarks/RESULTS.md     # replace the block between the speed_error markers

Tables: the packer (per variant, N, mu, p: seeds, median wall time and steps per packing, the
error of the seed means of z, n_m and dz against the reference with its combined standard
error, the smallest KS p-value of the three), the spectrum methods (time, memory, errors of
C, of the DOS and of w*), w*'s bootstrap half-width against seeds, and the kernel against
LAMMPS. An error is printed in bold when it exceeds twice its combined standard error (a
measured difference); otherwise it is within the noise of the seeds.
"""
import argparse
import csv
import math
import sys

BEGIN, END = "<!-- speed_error:begin -->", "<!-- speed_error:end -->"


def _f(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def _err(row, q):
    e, s = _f(row.get(f"{q}_error")), _f(row.get(f"{q}_error_se"))
    if not math.isfinite(e):
        return "-"
    txt = f"{e:+.4f} ± {s:.4f}"
    return f"**{txt}**" if math.isfinite(s) and abs(e) > 2 * s else txt


def packer_table(rows):
    out = ["| variant | N | mu | p | seeds | wall s | steps | z error | n_m error | dz error | min KS p |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ks = [_f(r.get(f"{q}_ks_p")) for q in ("z", "n_m", "dz")]
        ks = [k for k in ks if math.isfinite(k)]
        un = int(_f(r.get("n_unconverged")) or 0)
        seeds = f"{int(_f(r['n_seeds']))}" + (f" (+{un} unconverged)" if un else "")
        out.append(f"| {r['method']} | {int(_f(r['N']))} | {_f(r['mu']):g} | {_f(r['p']):g} | {seeds} | "
                   f"{_f(r['wall_time_s']):.2f} | {_f(r['steps']) / 1e3:.0f} k | {_err(r, 'z')} | "
                   f"{_err(r, 'n_m')} | {_err(r, 'dz')} | {min(ks):.2f} |" if ks else
                   f"| {r['method']} | {int(_f(r['N']))} | {_f(r['mu']):g} | {_f(r['p']):g} | {seeds} | "
                   f"{_f(r['wall_time_s']):.2f} | {_f(r['steps']) / 1e3:.0f} k | - | - | - | - |")
    return out


def spectrum_table(rows):
    out = ["| N | dof | method | setting | wall s | peak MB | max abs dC on bin edges | DOS L1 | abs dw* | against |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (_f(r["N"]), r["method"], _f(r["setting"]))):
        g = lambda k, fmt: (fmt.format(_f(r.get(k))) if math.isfinite(_f(r.get(k))) else "-")  # noqa: E731
        out.append(f"| {int(_f(r['N']))} | {int(_f(r['n_dof']))} | {r['method']} | {_f(r['setting']):g} | "
                   f"{g('wall_time_s', '{:.2f}')} | {g('peak_mem_mb', '{:.0f}')} | {g('count_error_max', '{:.0f}')} | "
                   f"{g('dos_l1', '{:.1e}')} | {g('omega_star_error', '{:.1e}')} | {r.get('reference', '')} |")
    return out


def bootstrap_table(rows):
    out = ["| mu | p | seeds | w* | 95 % half-width / w* |", "|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {_f(r['mu']):g} | {_f(r['p']):g} | {int(_f(r['seeds']))} | {_f(r['omega_star']):.4f} | "
                   f"{_f(r['half_width_rel']):.1%} |")
    return out


def kernel_table(rows):
    out = ["| N | code | us per particle-step | relative to fricjam |", "|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (_f(r["N"]), _f(r["ratio_to_fricjam"]))):
        out.append(f"| {int(_f(r['N']))} | {r['method']} | {_f(r['us_per_particle_step']):.4f} | "
                   f"{_f(r['ratio_to_fricjam']):.2f}x |")
    return out


def render(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows (is it the speed_error study's speed_error.csv?)")
    kind = lambda k: [r for r in rows if r.get("kind") == k]  # noqa: E731
    parts = [f"Generated from `{path}` by `python benchmarks/render_speed_error.py`.", ""]
    for title, k, fn in (("Packer", "packer", packer_table), ("Spectrum methods", "spectrum", spectrum_table),
                         ("w* bootstrap interval against seeds", "bootstrap", bootstrap_table),
                         ("Kernel against LAMMPS", "kernel", kernel_table)):
        if kind(k):
            parts += [f"**{title}**", ""] + fn(kind(k)) + [""]
    return "\n".join(parts)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("table")
    ap.add_argument("--splice", help="a Markdown file with the speed_error markers to update")
    a = ap.parse_args(argv)
    md = render(a.table)
    if not a.splice:
        print(md)
        return 0
    text = open(a.splice).read()
    if BEGIN not in text or END not in text:
        raise SystemExit(f"{a.splice}: no {BEGIN} ... {END} block to replace")
    head, rest = text.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    with open(a.splice, "w") as f:
        f.write(head + BEGIN + "\n" + md + "\n" + END + tail)
    return 0


if __name__ == "__main__":
    sys.exit(main())
