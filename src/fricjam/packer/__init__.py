"""The packer: compressing discs to a target pressure (model §2-3), with numba kernels.

* :mod:`fricjam.packer.contacts`: the pair loop over the contact law (fricjam.law.compiled).
* :mod:`fricjam.packer.neighbors`: cell lists and the domains of the threaded loop.
* :mod:`fricjam.packer.integrate`: the damped and FIRE integrators with the barostat.
* :mod:`fricjam.packer.pack`: the preparation protocol and its convergence test.

Imports fricjam.store, fricjam.spectrum (the rattlers of the convergence test), fricjam.law
and the shared modules.
"""
