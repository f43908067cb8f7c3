"""Optional dependencies: what only some users need is an extra of the package
(``pip install 'appld[plots]'`` for figures, ``'appld[bags]'`` for ROS bags), and using a
part without its extra is an ImportError that names the extra to install."""

from __future__ import annotations

import importlib


def missing_extra(module: str, extra: str, purpose: str) -> ImportError:
    """The error for `purpose` needing `module`, which comes with the package's `extra`."""
    return ImportError(f"{purpose} needs {module}, which is not installed: pip install 'appld[{extra}]'")


def require(module: str, extra: str, purpose: str):
    """Imports `module`, or raises :func:`missing_extra`'s error."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise missing_extra(module.split(".")[0], extra, purpose) from e
