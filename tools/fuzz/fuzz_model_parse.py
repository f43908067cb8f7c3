"""Fuzz target: bytes → the C model parser (``appld_model_parse`` through
``DeployedModel.from_text``) and, when it accepts them, the Python side of ``load_model``
and the parsed model's accessors. Bad input must be a ValueError."""

import json
import sys

import atheris
import numpy as np

with atheris.instrument_imports(include=["appld"]):
    from appld.model import Model
    from appld.native.binding import NativeError
    from appld.native.deploy import DeployedModel

sys.path.insert(0, __import__("os").path.dirname(__file__))
from harness import main
from seeds import tiny_model


def seeds():
    two = tiny_model().to_dict()
    # A single context: the file without a classifier.
    one = dict(two, contexts=two["contexts"][:1], classifier=None)
    for d in (two, one):
        yield json.dumps(d, allow_nan=True).encode()
        yield json.dumps(d, indent=1, allow_nan=True).encode()


def target(data: bytes) -> None:
    text = data.decode("utf-8", "replace")
    deployed = DeployedModel.from_text(text)
    for k in range(deployed.n_contexts):
        deployed.context_params(k)
        deployed.context_name(k)
    deployed.default_params()
    deployed.no_context_params()
    deployed.predict_scans(np.full((2, deployed.beams), 1.0))
    Model.from_dict(json.loads(text))


if __name__ == "__main__":
    main(target, seeds, (ValueError, NativeError))
