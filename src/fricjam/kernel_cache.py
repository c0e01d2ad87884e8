"""Where numba keeps the compiled kernels: a folder named by a digest of the kernels' source.

numba's on-disk cache (``cache=True``) checks only the timestamp of the file that defines a
cached function, so a kernel that inlines a function of another module
(``integrate.run_chunk`` inlines ``fricjam.law.compiled.normal``) would keep a stale compiled
contact law after that module is edited. Importing this module, before any kernel is
decorated, points numba's cache at ``__pycache__/numba-<digest of KERNEL_MODULES>``, so an
edit of any kernel module compiles afresh. A user's ``NUMBA_CACHE_DIR`` is respected.
Nothing is written to the environment, so a subprocess computes its own folder.
"""
import hashlib
import os
from pathlib import Path

import numba

KERNEL_MODULES = ("packer/contacts", "packer/integrate", "packer/neighbors", "packer/pack", "law/compiled", "law/hertz_mindlin",
                  "law/linear_spring")


def cache_dir() -> str:
    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for m in KERNEL_MODULES:
        h.update((here / f"{m}.py").read_bytes())
    return str(here / "__pycache__" / f"numba-{h.hexdigest()[:16]}")


if not os.environ.get("NUMBA_CACHE_DIR"):
    numba.config.CACHE_DIR = cache_dir()
