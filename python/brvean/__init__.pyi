# Type stub of the brvean package (the compiled _brvean and its wrappers).
# Results are dicts of the CLI's files: table name -> {column name -> numpy
# array}, and summaries of plain values; docs/python.md lists every key.
import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

__version__: str

class InputError(ValueError):
    """Bad input: the CLI's one-line message, naming the file, key or row."""

class RunError(RuntimeError):
    """A run that could not finish (e.g. a diverged coupling)."""

class BrveanWarning(UserWarning):
    """A warning of a brvean run (also in the result's "warnings")."""

class Config:
    """A loaded, validated config (load_config)."""
    @property
    def source(self) -> str: ...
    @property
    def title(self) -> str: ...
    def yaml(self) -> str: ...

Table = Dict[str, np.ndarray]
Result = Dict[str, Any]

def load_config(source: Union[str, os.PathLike, Mapping[str, Any], Config],
                overrides: Optional[Union[Mapping[str, Any], Sequence[str]]] = ...) -> Config: ...
def simulate(config: Config) -> Result:
    """Keys: response, static_response, wheel_forces, vehicle_response (Table),
    envelopes (with outputs.envelopes), summary, warnings (List[str])."""
def modes(config: Config, count: int = ...) -> Result:
    """Keys: frequencies_hz (ndarray), kinds (List[str]), half_waves."""
def influence(config: Config, unit: bool = ..., step: float = ...) -> Table:
    """Keys: position, then one array per output (as influence.csv)."""
def identify(config: Config) -> Result:
    """Keys: forces (Table), static_axle_weights, gross_weight,
    axle_group_weights, fit, prior, model_adequacy, estimated (with
    identification.estimate), discretization_check (with
    identification.discretization_check), warnings (List[str]), warning (str), ..."""
def calibrate(config: Config, progress: Optional[Callable[[Dict[str, Any]], Any]] = ...) -> Result:
    """Keys: parameters ({path: {initial, estimate, std_dev, bounds}}),
    cost_initial, cost_final, iterations, model_adequacy, warnings,
    calibrated (Config), ..."""
def spectrum(table: Union[Mapping[str, Any], str, os.PathLike], columns: Optional[Sequence[str]] = ...,
             window: str = ..., detrend: str = ..., pad: int = ..., peaks: int = ..., fmin: float = ...,
             fmax: float = ...) -> Result:
    """Keys: spectrum (Table: frequency and one density per column), peaks
    ({column: [{frequency_hz, density}]}), sampling_hz, resolution_hz."""
def to_frame(table: Mapping[str, np.ndarray]) -> Any:
    """The table as a pandas DataFrame (ImportError without pandas)."""
PathLike = Union[str, os.PathLike]
Overrides = Optional[Union[Mapping[str, Any], Sequence[str]]]
def sweep(config: PathLike, vary: Union[str, Sequence[str]], output: PathLike, jobs: int = ...,
          overrides: Overrides = ..., progress: Optional[Callable[[int, int], Any]] = ...) -> Result:
    """Keys: status, output, table (sweep.csv), summary (sweep.yaml)."""
def batch(config: PathLike, manifest: PathLike, output: PathLike, command: str = ..., jobs: int = ...,
          overrides: Overrides = ..., progress: Optional[Callable[[int, int], Any]] = ...) -> Result:
    """Keys: status, output, table (batch.csv), summary (batch.yaml)."""
def plan(config: PathLike, output: PathLike, overrides: Overrides = ...) -> Result:
    """Keys: status, output, summary (plan.yaml), table (plan_noise.csv), gauges (plan_gauges.csv)."""
def wim(config: PathLike, output: PathLike, overrides: Overrides = ...,
        progress: Optional[Callable[[int, int], Any]] = ...) -> Result:
    """Keys: status, output, table (vehicles.csv), summary (wim.yaml), accuracy."""
def version() -> str: ...
