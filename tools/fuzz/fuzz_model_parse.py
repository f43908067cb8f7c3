"""Fuzz target: bytes → the C model parser (``appld_model_parse`` through
``DeployedModel.from_text``) and, when it accepts them, the Python side of ``load_model``
and the parsed model's accessors. Bad input must be a ValueError."""

import json
import sys

import atheris
import numpy as np

with atheris.instrument_imports(include=["appld"]):
    import appld
    from appld.model import Model
    from appld.native.binding import NativeError
    from appld.native.deploy import DeployedModel

sys.path.insert(0, __import__("os").path.dirname(__file__))
from harness import main
from seeds import short_demo


def seeds():
    demo = short_demo()
    t0, t1 = float(demo.scan_times[0]), float(demo.cmd_times[-1]) + 0.01
    for segments in ([(t0, t1)], [(t0, 0.5 * (t0 + t1)), (0.5 * (t0 + t1), t1)]):
        model = appld.tune(
            demo,
            "dwa",
            max_evals=2,
            no_context_evals=2,
            segmenter=lambda _d, s=segments: s,
            merge_threshold=None,
            seed=0,
            validate=False,
        )
        yield json.dumps(model.to_dict(), allow_nan=True).encode()
        yield json.dumps(model.to_dict(), indent=1, allow_nan=True).encode()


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
