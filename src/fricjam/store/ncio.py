"""Self-describing netCDF files: atomic writing, checked reading, CF-style metadata.

Contract
--------
* :class:`NcData` is a light in-memory netCDF file (variables with dims, values and
  attributes, plus global attributes), read and written with netCDF4 directly: the
  per-packing stages (packings, classes, dynamical matrices, modes) use it, so a job does not
  pay for importing xarray and pandas. Its variables (:class:`Var`) are (dims, values, attrs)
  tuples, which ``xarray.Dataset`` also accepts, so one :func:`var` serves both.
* :func:`write_atomic` writes an :class:`NcData` or an ``xarray.Dataset`` under a temporary
  name (``.NAME.tmp-*``) in the target folder and renames it into place, so a killed run
  never leaves a partial file under the final name and an existing file is only replaced by a
  complete one; the next writer of the same output removes temporaries a killed writer left.
  Every file is tagged with ``fricjam_kind``, ``fricjam_version`` and ``Conventions``.
* :func:`open_checked` reads a fricjam file fully into an :class:`NcData` and checks its
  ``fricjam_kind`` and required variables; :func:`open_dataset_checked` does the same into an
  ``xarray.Dataset`` (the study dataset); :func:`read_attrs` reads the global attributes
  alone. A missing, truncated, corrupt or foreign file
  raises :class:`FileFormatError` naming the file.
"""
from __future__ import annotations

import glob
import os
import tempfile
from typing import NamedTuple

import numpy as np

from fricjam import __version__


class FileFormatError(ValueError):
    """A fricjam input file is missing, truncated, corrupt or of the wrong kind."""


class WriteFailed(ValueError):
    """An output could not be written (disk full, permission); nothing partial is left."""


class Var(NamedTuple):
    """One variable: dims (tuple of names), values (ndarray), attrs (dict)."""

    dims: tuple
    values: np.ndarray
    attrs: dict

    def __float__(self):
        return float(self.values)

    def __int__(self):
        return int(self.values)


def var(dims, data, units: str, long_name: str, **attrs) -> Var:
    """A variable with CF ``units`` and ``long_name``."""
    dims = (dims,) if isinstance(dims, str) else tuple(dims)
    return Var(dims, np.asarray(data), dict(units=units, long_name=long_name, **attrs))


class NcData:
    """An in-memory netCDF file: ``variables`` {name: Var} and global ``attrs``."""

    def __init__(self, variables: dict, attrs: dict | None = None):
        self.variables = dict(variables)
        self.attrs = dict(attrs or {})

    def __getitem__(self, name: str) -> Var:
        return self.variables[name]

    def __contains__(self, name: str) -> bool:
        return name in self.variables

    @property
    def sizes(self) -> dict:
        out = {}
        for v in self.variables.values():
            out.update(zip(v.dims, np.shape(v.values)))
        return out


def check_writable(path: str, suffix: str | None = ".nc") -> None:
    """Raise ValueError naming ``path`` if its name does not end in ``suffix`` (fricjam's files
    are netCDF, ``.nc``; None: any name) or its folder cannot be created or written."""
    if suffix is not None and not str(path).endswith(suffix):
        kind = {".nc": "netCDF", ".json": "JSON"}.get(suffix, suffix)
        raise ValueError(f"parameter 'out' = {path!r}: the output is a {kind} file, its name must "
                         f"end in {suffix}")
    folder = os.path.dirname(os.path.abspath(path)) or "."
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"output path {path!r}: cannot create folder ({exc.strerror})") from None
    if not os.access(folder, os.W_OK):
        raise ValueError(f"output path {path!r}: folder {folder!r} is not writable")
    if os.path.isdir(path):
        raise ValueError(f"output path {path!r} is a directory")


def _attr_value(v):
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    return v


def _write_nc4(data: NcData, path: str) -> None:
    import netCDF4

    with netCDF4.Dataset(path, "w", format="NETCDF4") as nc:
        for v in data.variables.values():
            for dim, n in zip(v.dims, np.shape(v.values)):
                if dim not in nc.dimensions:
                    nc.createDimension(dim, n)
        for name, v in data.variables.items():
            arr = np.asarray(v.values)
            if arr.dtype == bool:
                arr = arr.astype(np.int8)
            kind = str if arr.dtype.kind in "UO" else arr.dtype
            out = nc.createVariable(name, kind, v.dims)
            out.setncatts({k: _attr_value(a) for k, a in v.attrs.items()})
            if kind is str:
                for idx in np.ndindex(arr.shape):
                    out[idx] = str(arr[idx])
            else:
                out[...] = arr
        nc.setncatts({k: _attr_value(a) for k, a in data.attrs.items()})


def write_atomic(data, path: str, kind: str) -> None:
    """Write ``data`` (NcData or xarray.Dataset) to ``path`` (netCDF4) atomically, tagged with
    kind and code version."""
    tags = dict(fricjam_kind=kind, fricjam_version=__version__, Conventions="CF-1.10")
    if isinstance(data, NcData):
        data = NcData(data.variables, {**data.attrs, **tags})
    else:
        data = data.copy()
        data.attrs.update(tags)
        for k, v in list(data.attrs.items()):
            data.attrs[k] = _attr_value(v)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    prefix = f".{os.path.basename(path)}.tmp-"
    for stale in glob.glob(os.path.join(glob.escape(folder), prefix + "*")):
        os.remove(stale)  # left by a killed writer of this same output
    try:
        fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=".nc", dir=folder)
    except OSError as exc:
        raise WriteFailed(f"cannot write {path!r}: {exc.strerror or exc}; nothing was written") from None
    os.close(fd)
    try:
        if isinstance(data, NcData):
            _write_nc4(data, tmp)
        else:
            data.to_netcdf(tmp, engine="netcdf4")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except (OSError, RuntimeError) as exc:  # disk full, permission: netCDF says "HDF error"
        _remove(tmp)
        raise WriteFailed(f"cannot write {path!r} ({exc}): disk full or not writable? nothing was written") from None
    except BaseException:
        _remove(tmp)
        raise


def _remove(tmp: str) -> None:
    if os.path.exists(tmp):
        os.remove(tmp)


def _read_nc4(path: str) -> NcData:
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        nc.set_auto_mask(False)
        variables = {}
        for name, v in nc.variables.items():
            variables[name] = Var(tuple(v.dimensions), np.asarray(v[...]),
                                  {a: v.getncattr(a) for a in v.ncattrs()})
        attrs = {a: nc.getncattr(a) for a in nc.ncattrs()}
    return NcData(variables, attrs)


def _check(path: str, kind: str, found, names, required) -> None:
    if found != kind:
        raise FileFormatError(f"{path}: expected a fricjam {kind!r} file, found {found!r}")
    missing = [v for v in required if v not in names]
    if missing:
        raise FileFormatError(f"{path}: missing variables {missing}")


def _readable(path: str, read):
    """read(path), with a missing, truncated or corrupt file raised as FileFormatError."""
    if not os.path.exists(path):
        raise FileFormatError(f"{path}: no such file")
    try:
        return read(path)
    except Exception as exc:  # netCDF4 raises OSError/RuntimeError for truncated files
        raise FileFormatError(f"{path}: not a readable netCDF file "
                              f"(truncated or corrupt?): {exc}") from None


def open_checked(path: str, kind: str, required=()) -> NcData:
    """Read a fricjam file of the given kind fully into memory, or raise FileFormatError."""
    data = _readable(path, _read_nc4)
    _check(path, kind, data.attrs.get("fricjam_kind"), data.variables, required)
    return data


def _read_attrs(path: str) -> dict:
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        return {a: nc.getncattr(a) for a in nc.ncattrs()}


def read_attrs(path: str, kind: str) -> dict:
    """The global attributes of a fricjam file of the given kind, without reading its
    variables, or raise FileFormatError."""
    attrs = _readable(path, _read_attrs)
    _check(path, kind, attrs.get("fricjam_kind"), (), ())
    return attrs


def global_attrs(path: str) -> dict:
    """The global attributes of any fricjam file, whatever its kind (FileFormatError if unreadable)."""
    return _readable(path, _read_attrs)


def _load_dataset(path: str):
    import xarray as xr

    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def open_dataset_checked(path: str, kind: str, required=()):
    """As :func:`open_checked`, into an ``xarray.Dataset`` (loaded into memory)."""
    ds = _readable(path, _load_dataset)
    _check(path, kind, ds.attrs.get("fricjam_kind"), ds.variables, required)
    return ds
