"""The spectrum: from a packing's contacts to its classes, dynamical matrix, modes and DOS.

* :mod:`fricjam.spectrum.classify`: rattlers, z, n_m, dz (model §4).
* :mod:`fricjam.spectrum.dynmat`: the dynamical matrix, eq. (2), per treatment (model §5).
* :mod:`fricjam.spectrum.eigen`: dense spectra, slicing, the lowest modes, LAPACK's tolerance.
* :mod:`fricjam.spectrum.dos`: counts on the w grid, the smoothed DOS, omega* (model §6).
* :mod:`fricjam.spectrum.measures`: the DOS's shape measures (plateau slope, distances).

Imports fricjam.store, fricjam.law and the shared modules; never the packer or a study.
"""
