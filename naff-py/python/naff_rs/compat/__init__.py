"""Drop-in replacements for other frequency-analysis packages, computed by naff-rs.

:mod:`naff_rs.compat.nafflib` has the functions, signatures, defaults and return
conventions of nafflib 2.1.1 (``from naff_rs.compat import nafflib``, or
``sys.modules["nafflib"] = naff_rs.compat.nafflib`` before the client imports it).
The differences are listed in its docstring and in ``docs/compat_nafflib.md``.
"""

from . import nafflib

__all__ = ["nafflib"]
