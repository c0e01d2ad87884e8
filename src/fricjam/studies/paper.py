"""The default study's page numbers (the paper's figures' study, results/dataset.nc), in one pass.

Contract
--------
:func:`study` takes the default study's dataset (:func:`fricjam.studies.dataset.build_dataset`)
and returns one :class:`PaperStudy`: the dataset (its fit and per-(mu, p) values are printed as
they are), the paper's three observations of fig 1 for its packings (its seeds as a one-protocol
preparation table, :func:`fricjam.studies.preparation.preparation_table`, and
:func:`fricjam.studies.preparation_findings.observation_numbers`; the damping's observation
needs protocols that differ in the drag, the preparation study), the protocol it ran, and the
law across the change of n_m where n_m has two populations
(:func:`fricjam.studies.linearity.across_populations`). fricjam.pages.report.paper_page writes it.

z, n_m, dz dimensionless; w = omega / u(p) (fricjam.law).
"""
from __future__ import annotations

import json
from dataclasses import dataclass

from fricjam.params import PROTOCOL_DEFAULTS
from fricjam.studies.linearity import across_populations
from fricjam.studies.preparation import preparation_table
from fricjam.studies.preparation_findings import observation_numbers


@dataclass(frozen=True)
class PaperStudy:
    dataset: object
    protocol: dict       # the study's protocol (PROTOCOL_DEFAULTS with its config's overrides)
    observations: dict   # observation_numbers of its seeds as a one-protocol table
    across: list         # across_populations rows


def seeds_table(ds):
    """The dataset's packings as a one-protocol preparation table ("this study"), and its protocol."""
    settings = json.loads(ds.attrs.get("config", "{}"))
    proto = {**PROTOCOL_DEFAULTS, **settings.get("config", {}).get("protocol", {})}
    n = int(settings.get("N", 0))
    rows = []
    for i, mu in enumerate(ds["mu"].values):
        for j, p in enumerate(ds["p"].values):
            for s in range(ds.sizes["seed"]):
                g = lambda q: float(ds[q].values[i, j, s])  # noqa: E731
                rows.append(dict(protocol="this study", N=n, mu=float(mu), p=float(p), seed=s,
                                 converged=int(g("converged")), z=g("z"), n_m=g("n_m"), dz=g("dz"),
                                 steps=g("steps"), wall_time_s=g("wall_time_s"),
                                 n_nonrattlers=g("n_nonrattlers"), eps_f=ds.attrs.get("eps_f"),
                                 rule=ds.attrs.get("rattler_rule")))
    return preparation_table(rows, {"this study": {}}, proto), proto


def study(ds) -> PaperStudy:
    """The default study's page numbers from its dataset, in one pass."""
    table, proto = seeds_table(ds)
    return PaperStudy(dataset=ds, protocol=proto, observations=observation_numbers(table),
                      across=across_populations(ds))


__all__ = ["PaperStudy", "seeds_table", "study"]
