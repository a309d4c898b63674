"""Type hints of the compiled module ``sinew._sinew`` (used through ``sinew``)."""

from typing import Any, Dict, Optional, Tuple

import numpy as np
import numpy.typing as npt

class SinewError(Exception):
    """Any error of sinew; the message is the one ``sinew run`` prints."""

class InputError(SinewError):
    """A model, scenario or override that cannot be used (nothing was run)."""

class IntegrationError(SinewError):
    """The integration failed; ``result`` holds the samples up to the failure."""

    result: Any

def load_model(path: str) -> str: ...
def run(
    scenario: str,
    overrides_json: str = "{}",
    out: Optional[str] = None,
    publish: bool = False,
    run_id: Optional[str] = None,
    plots: bool = True,
    force: bool = False,
) -> Dict[str, Any]: ...

class Subscription:
    def __init__(self, run_id: str, wait: float = 10.0) -> None: ...
    def description_json(self) -> str: ...
    def next_sample(self) -> Optional[Tuple[int, float, bool, npt.NDArray[np.float64]]]: ...
    def outcome(self) -> Optional[Tuple[str, Optional[str], int, str]]: ...
    def counts(self) -> Tuple[int, int]: ...
