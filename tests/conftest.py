"""Shared, seeded fixtures: small finished packings made by the packer itself."""
import numpy as np
import pytest

from fricjam.packer.pack import prepare
from fricjam.params import ContactParams, ProtocolParams


@pytest.fixture(scope="session")
def packings():
    """Finished packings keyed by (n, mu, p, seed) (cached for the session)."""
    cache = {}

    def get(n=48, mu=0.3, p=1e-4, seed=1, **kw):
        key = (n, mu, p, seed, tuple(sorted(kw.items())))
        if key not in cache:
            cache[key] = prepare(n, seed, ContactParams(mu=mu), p, ProtocolParams(**kw), progress=None)
        return cache[key]

    return get


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


SLOW_MARKERS = ("workflow", "slurm", "lammps")


def pytest_collection_modifyitems(config, items):
    """End-to-end Snakemake runs, SLURM and LAMMPS are slow too: `pytest -m "not slow"` is the
    quick loop between edits (README), the full command runs everything."""
    for item in items:
        if any(item.get_closest_marker(m) for m in SLOW_MARKERS):
            item.add_marker(pytest.mark.slow)
