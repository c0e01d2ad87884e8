"""Self-describing netCDF files: atomic writing, checked reading, CF-style metadata.

Contract
--------
* :func:`write_atomic` writes a dataset under a temporary name (``.NAME.tmp-*``) in the
  target folder and renames it into place, so a killed run never leaves a partial file under
  the final name and an existing file is only replaced by a complete one; the next writer of
  the same output removes temporaries a killed writer left.
* :func:`open_checked` opens a file produced by fricjam, loads it into memory and checks its
  ``fricjam_kind`` attribute and required variables; a missing, truncated or foreign file
  raises :class:`FileFormatError` naming the file.
* :func:`var` builds a variable with ``units`` and ``long_name``.
"""
from __future__ import annotations

import glob
import os
import tempfile

import numpy as np
import xarray as xr

from fricjam import __version__


class FileFormatError(ValueError):
    """A fricjam input file is missing, truncated, corrupt or of the wrong kind."""


def var(dims, data, units: str, long_name: str, **attrs) -> xr.Variable:
    """An xarray variable with CF ``units`` and ``long_name``."""
    return xr.Variable(dims, data, attrs=dict(units=units, long_name=long_name, **attrs))


def check_writable(path: str) -> None:
    """Raise ValueError naming ``path`` if its folder cannot be created or written."""
    folder = os.path.dirname(os.path.abspath(path)) or "."
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"output path {path!r}: cannot create folder ({exc.strerror})") from None
    if not os.access(folder, os.W_OK):
        raise ValueError(f"output path {path!r}: folder {folder!r} is not writable")
    if os.path.isdir(path):
        raise ValueError(f"output path {path!r} is a directory")


def write_atomic(ds: xr.Dataset, path: str, kind: str) -> None:
    """Write ``ds`` to ``path`` (netCDF4) atomically, tagging it with kind and code version."""
    ds = ds.copy()
    ds.attrs.update(fricjam_kind=kind, fricjam_version=__version__, Conventions="CF-1.10")
    for k, v in list(ds.attrs.items()):
        if isinstance(v, (bool, np.bool_)):
            ds.attrs[k] = int(v)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    prefix = f".{os.path.basename(path)}.tmp-"
    for stale in glob.glob(os.path.join(glob.escape(folder), prefix + "*")):
        os.remove(stale)  # left by a killed writer of this same output
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=".nc", dir=folder)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def open_checked(path: str, kind: str, required=()) -> xr.Dataset:
    """Load a fricjam file of the given kind fully into memory, or raise FileFormatError."""
    if not os.path.exists(path):
        raise FileFormatError(f"{path}: no such file")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except Exception as exc:  # netCDF4 raises OSError/RuntimeError for truncated files
        raise FileFormatError(f"{path}: not a readable netCDF file "
                              f"(truncated or corrupt?): {exc}") from None
    found = ds.attrs.get("fricjam_kind")
    if found != kind:
        raise FileFormatError(f"{path}: expected a fricjam {kind!r} file, found {found!r}")
    missing = [v for v in required if v not in ds.variables]
    if missing:
        raise FileFormatError(f"{path}: missing variables {missing}")
    return ds
