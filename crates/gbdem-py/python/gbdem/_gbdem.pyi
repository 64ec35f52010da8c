"""Type stubs of the compiled part of gbdem (see gbdem/__init__.py for the public API)."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike[str]]
_Progress = Optional[Callable[[str, float, str], Any]]

class ConfigError(ValueError):
    """A material file, an override or a study spec is invalid."""

    file: str
    """The file (or ``<preset NAME>``), empty when not known."""
    key: str
    """The full key path, e.g. ``genesis.porosity``, empty when not known."""
    message: str
    """What was expected and what was found."""

class Material:
    """A material model: a preset or a material file, with overrides."""

    @staticmethod
    def preset(name: str) -> Material: ...
    @staticmethod
    def from_toml(path: _Path) -> Material: ...
    def with_set(self, values: Dict[str, Union[bool, int, float, str, List[Any]]]) -> Material: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def overrides(self) -> List[str]: ...
    @property
    def source(self) -> Tuple[str, str]: ...

class Specimen:
    """A generated specimen; arrays in SI (m)."""

    @staticmethod
    def generate(
        material: Material,
        *,
        quick: bool = False,
        seed: Optional[int] = None,
        threads: Optional[int] = None,
        disc: bool = False,
    ) -> Specimen: ...
    def save(self, dir: _Path) -> str: ...
    @staticmethod
    def load(dir: _Path) -> Specimen: ...
    def __len__(self) -> int: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """Particle centres (m), shape (N, 3)."""
    @property
    def radii(self) -> npt.NDArray[np.float64]:
        """Particle radii (m), shape (N,)."""
    @property
    def minerals(self) -> npt.NDArray[np.uint8]:
        """Mineral id of each particle (index into ``mineral_names``), shape (N,)."""
    @property
    def grains(self) -> npt.NDArray[np.uint32]:
        """Grain id of each particle, shape (N,)."""
    @property
    def mineral_names(self) -> List[str]: ...
    @property
    def seed(self) -> int: ...
    @property
    def porosity(self) -> float: ...
    @property
    def material_toml(self) -> str: ...

def run_lab(
    command: str,
    material: Material,
    *,
    quick: bool = False,
    seed: Optional[int] = None,
    out: Optional[_Path] = None,
    resume: bool = False,
    threads: Optional[int] = None,
    progress: _Progress = None,
    confinement_mpa: Optional[Sequence[float]] = None,
    specimen: Optional[_Path] = None,
) -> str: ...
def run_study(
    kind: str,
    spec: _Path,
    *,
    out: Optional[_Path] = None,
    threads_per_case: int = 1,
    threads: Optional[int] = None,
    progress: _Progress = None,
) -> str: ...
def confinement_dir(folder: _Path, c_mpa: float) -> str: ...
def version() -> str: ...
def presets() -> List[str]: ...
