"""sinew from Python: musculoskeletal simulation in which bones bend.

Load a model, run a scenario into NumPy arrays, follow a live run::

    import sinew
    model = sinew.Model.load("models/forearm/forearm.yaml")
    result = sinew.run("scenarios/forearm_active.yaml",
                       overrides={"model.muscles.biceps.max_isometric_force": 700.0,
                                  "scenario.duration": 0.2})
    result.time, result["elbow.q"], result.strain_profiles["forearm"]

Units are SI (s, m, N, rad) as in the files ``sinew run`` writes
(``docs/outputs.md``). Errors raise :class:`SinewError` (and its subclasses
:class:`InputError`, :class:`IntegrationError`) with the message the command
line prints.
"""

from ._sinew import InputError, IntegrationError, SinewError
from ._model import Model
from ._result import Result, StrainProfiles, run
from ._study import read_study, sweep
from . import live

__all__ = [
    "Model",
    "Result",
    "StrainProfiles",
    "run",
    "sweep",
    "read_study",
    "live",
    "SinewError",
    "InputError",
    "IntegrationError",
]
