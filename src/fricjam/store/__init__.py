"""The store: file formats and where files live (the ground of the stages, beside fricjam.law).

* :mod:`fricjam.store.ncio`: netCDF writing (atomic, CF attributes) and checked reading.
* :mod:`fricjam.store.records`: the per-packing file kinds (packing, classes, dynmat, modes),
  one writer and one checked reader each.
* :mod:`fricjam.store.paths`: the results tree, named by N, protocol and contact law.
* :mod:`fricjam.store.contactset`: the one contact structure (flat arrays i, j, n, delta, f_n,
  f_t, k_n, k_t, mobilized) that the classification and the dynamical matrix share.

Imports only fricjam.law and the shared modules of fricjam itself (params, stats, text, ...).
"""
