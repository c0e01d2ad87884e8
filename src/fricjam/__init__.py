"""fricjam: jamming of frictional discs in the generalized isostaticity picture.

A reproduction of Henkes, van Hecke & van Saarloos, EPL 90, 14003 (2010). The physics is
written down in docs/model.md; units are mean diameter 1, Hertz prefactor k_n0 = 1, areal density 1.
"""

__version__ = "0.1.0"
