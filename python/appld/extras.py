"""Optional dependencies: what only some users need is an extra of the package
(``pip install 'appld[plots]'`` for figures, ``'appld[bags]'`` for ROS bags), and using a
part without its extra is an ImportError that names the extra to install."""

from __future__ import annotations

import importlib


def require(module: str, extra: str, purpose: str):
    """Imports `module`, or raises ImportError saying that `purpose` needs the `extra`."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        top = module.split(".")[0]
        raise ImportError(f"{purpose} needs {top}, which is not installed: "
                          f"pip install 'appld[{extra}]'") from e
