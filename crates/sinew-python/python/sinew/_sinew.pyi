"""Type hints of the compiled module ``sinew._sinew`` (used through ``sinew``)."""

from typing import Any, Dict, Optional, Tuple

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
    wait_for_consumers: int = 0,
    plots: bool = True,
    force: bool = False,
) -> Dict[str, Any]: ...

def sweep(study: str, out: Optional[str] = None, jobs: Optional[int] = None, keep_outputs: bool = False) -> Tuple[str, str]: ...
def study_table(dir: str) -> Tuple[str, int]: ...

class F64Buffer:
    """Read-only float64 values of a run, for ``numpy.frombuffer`` (buffer protocol)."""

    def __len__(self) -> int: ...

class Subscription:
    def __init__(self, run_id: str, wait: float = 10.0) -> None: ...
    def description_json(self) -> str: ...
    def next_sample(self) -> Optional[Tuple[int, float, bool, F64Buffer]]: ...
    def outcome(self) -> Optional[Tuple[str, Optional[str], int, str]]: ...
    def counts(self) -> Tuple[int, int]: ...
