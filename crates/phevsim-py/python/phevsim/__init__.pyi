import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

class InputError(ValueError): ...
class SolverError(RuntimeError): ...

class Vehicle:
    @classmethod
    def builtin(cls, name: str) -> Vehicle: ...
    @classmethod
    def from_toml(cls, path: Union[str, os.PathLike[str]]) -> Vehicle: ...
    @property
    def name(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def with_values(self, values: Mapping[str, Any]) -> Vehicle: ...

class Cycle:
    @classmethod
    def builtin(cls, name: str) -> Cycle: ...
    @classmethod
    def from_file(cls, path: Union[str, os.PathLike[str]]) -> Cycle: ...
    @classmethod
    def from_arrays(
        cls,
        time_s: Sequence[float],
        speed_mps: Sequence[float],
        grade: Optional[Sequence[float]] = None,
        *,
        name: str = "arrays",
    ) -> Cycle: ...
    @property
    def name(self) -> str: ...
    @property
    def duration_s(self) -> float: ...
    def __len__(self) -> int: ...

class Result:
    @property
    def summary(self) -> Dict[str, float]: ...
    @property
    def history(self) -> Dict[str, np.ndarray]: ...
    def to_pandas(self) -> Any: ...
    def to_polars(self) -> Any: ...

def run(
    vehicle: Vehicle,
    cycle: Cycle,
    *,
    mode: str = "backward",
    model: str = "ers",
    strategy: Optional[str] = None,
    fixed_step_s: Optional[float] = None,
) -> Result: ...
def run_scenario(
    path: Union[str, os.PathLike[str]], out_dir: Union[str, os.PathLike[str], None] = None
) -> List[Dict[str, Any]]: ...
def sweep(
    vehicle: Vehicle,
    grid: Union[Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]],
    cycles: Union[Cycle, str, Sequence[Union[Cycle, str]]],
    *,
    client: Any = None,
    mode: str = "backward",
    model: str = "ers",
    fixed_step_s: Optional[float] = None,
    batch_size: int = 64,
    threads: Optional[int] = None,
) -> Any: ...
