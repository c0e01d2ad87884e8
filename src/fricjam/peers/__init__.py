"""The peers: other codes. :mod:`fricjam.peers.lammps_peer` runs LAMMPS on our states (the
force comparison, the speed benchmark); :mod:`fricjam.peers.importers` reads packings made
elsewhere (LAMMPS data and dump files, contacts CSV) into fricjam's records.
"""
