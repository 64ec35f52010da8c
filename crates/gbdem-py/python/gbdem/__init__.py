"""gbdem from Python: materials, specimens, lab tests and studies, results as numpy arrays.

The calls run the same library code as the ``gbdem`` command line, into the same run folders,
so a run made here and one made with the CLI from the same inputs and seed give the same
files bit for bit. Units are in the names, as in the material file: ``ucs_mpa``,
``confinement_mpa``, ``axial_strain`` (–); arrays of particles are in SI (m).

>>> import gbdem
>>> r = gbdem.ucs(gbdem.preset("mudstone"), quick=True, seed=1)
>>> r.summary["ucs_mpa"]

Ctrl-C stops a run with its state saved (``KeyboardInterrupt``); the same call with
``resume=True`` and the same ``out`` continues it. Nothing is printed unless a ``progress``
callback is given (``progress=True`` shows a tqdm bar when tqdm is installed, else a line per
update on stderr).
"""

from __future__ import annotations

import csv
import json
import os
import sys
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from ._gbdem import ConfigError, Material, Specimen, presets, version
from . import _gbdem

__all__ = [
    "ConfigError",
    "Material",
    "Specimen",
    "Run",
    "Series",
    "Study",
    "preset",
    "presets",
    "ucs",
    "brazilian",
    "triaxial",
    "sweep",
    "calibrate",
    "read_table",
    "version",
]

__version__ = version()

PathLike = Union[str, "os.PathLike[str]"]
Progress = Union[None, bool, Callable[[str, float, str], Any]]


def preset(name: str) -> Material:
    """A built-in material preset: ``"mudstone"`` (the paper's parameters) or
    ``"mudstone-lab"`` (calibrated to the lab values); see ``gbdem.presets()``."""
    return Material.preset(name)


def read_table(path: PathLike) -> Dict[str, np.ndarray]:
    """A CSV file of a run folder as a dict of columns, in file order.

    A column whose every value is an integer literal is ``int64``, any other numeric column
    ``float64``, and a column with text (crack modes, minerals) a numpy ``str`` array. An
    empty table gives empty ``float64`` columns.
    """
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    out: Dict[str, np.ndarray] = {}
    for k, name in enumerate(header):
        values = [r[k] if k < len(r) else "" for r in body]
        out[name] = _column(values)
    return out


def _column(values: List[str]) -> np.ndarray:
    if not values:
        return np.zeros(0, dtype=np.float64)
    try:
        return np.array([int(v) for v in values], dtype=np.int64)
    except ValueError:
        pass
    try:
        return np.array([float(v) for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def _read_json(path: Path) -> Dict[str, Any]:
    with open(path) as f:
        return json.load(f)


class Run:
    """A finished lab run: its folder and what it wrote.

    ``summary`` is ``summary.json`` as a dict (the typed summary, ``summary_version`` 1);
    ``history``, ``cracks`` and ``ae_events`` are ``history.csv``, ``cracks.csv`` and
    ``ae_events.csv`` as dicts of numpy arrays (see ``read_table`` for the dtypes): one row
    per history record, per crack and per acoustic-emission event.
    """

    def __init__(self, folder: PathLike):
        self.folder = Path(folder)
        if not (self.folder / "summary.json").is_file():
            raise ConfigError(f"{self.folder}: not a finished gbdem run (no summary.json)")
        self._cache: Dict[str, Any] = {}

    @classmethod
    def open(cls, folder: PathLike) -> "Run":
        """Read a finished run folder (made here or by the CLI)."""
        return cls(folder)

    def _table(self, name: str) -> Dict[str, np.ndarray]:
        if name not in self._cache:
            self._cache[name] = read_table(self.folder / name)
        return self._cache[name]

    @property
    def summary(self) -> Dict[str, Any]:
        if "summary" not in self._cache:
            self._cache["summary"] = _read_json(self.folder / "summary.json")
        return self._cache["summary"]

    @property
    def history(self) -> Dict[str, np.ndarray]:
        return self._table("history.csv")

    @property
    def cracks(self) -> Dict[str, np.ndarray]:
        return self._table("cracks.csv")

    @property
    def ae_events(self) -> Dict[str, np.ndarray]:
        return self._table("ae_events.csv")

    @property
    def stress_strain(self) -> Dict[str, np.ndarray]:
        """``stress_strain.csv``: strains in % and the axial stress in MPa."""
        return self._table("stress_strain.csv")

    def __repr__(self) -> str:
        s = self.summary
        return f"<gbdem.Run {s.get('test')} {self.folder}>"


class Series:
    """A triaxial series: the Mohr–Coulomb summary (``summary``) and one ``Run`` per
    confinement (``runs``, in the order of ``confinements_mpa``)."""

    def __init__(self, folder: PathLike):
        self.folder = Path(folder)
        self.summary: Dict[str, Any] = _read_json(self.folder / "summary.json")
        plan = _read_json(self.folder / "run.json")
        self.confinements_mpa: List[float] = list(plan.get("confinements_mpa", []))
        self.runs: List[Run] = [
            Run(_confinement_dir(self.folder, c)) for c in self.confinements_mpa
        ]

    def __repr__(self) -> str:
        return f"<gbdem.Series {len(self.runs)} triaxial runs {self.folder}>"


def _confinement_dir(folder: Path, c_mpa: float) -> Path:
    return Path(_gbdem.confinement_dir(os.fspath(folder), float(c_mpa)))


class Study:
    """A finished sweep or calibration folder: its tables (``tables``: every CSV of the
    folder by file name) and JSON files (``files``)."""

    def __init__(self, folder: PathLike):
        self.folder = Path(folder)
        self.tables: Dict[str, Dict[str, np.ndarray]] = {
            p.name: read_table(p) for p in sorted(self.folder.glob("*.csv"))
        }
        self.files: Dict[str, Any] = {
            p.name: _read_json(p) for p in sorted(self.folder.glob("*.json"))
        }

    def __repr__(self) -> str:
        return f"<gbdem.Study {self.folder}: {', '.join(self.tables)}>"


def _progress(progress: Progress) -> Optional[Callable[[str, float, str], Any]]:
    if progress is None or progress is False:
        return None
    if progress is True:
        return _default_progress()
    if not callable(progress):
        raise TypeError("progress: expected None, a bool or a callable (test, fraction, message)")
    return progress


def _default_progress() -> Callable[[str, float, str], Any]:
    try:
        from tqdm import tqdm  # type: ignore
    except ImportError:
        tqdm = None
    bars: Dict[str, Any] = {}
    shown: Dict[str, int] = {}

    def update(test: str, fraction: float, message: str) -> None:
        if tqdm is None:
            # a line each time the run passes another tenth of its strain limit
            tenth = int(10 * fraction)
            if tenth > shown.get(test, -1):
                shown[test] = tenth
                print(f"{test}: {100 * fraction:5.1f} % {message}", file=sys.stderr)
            return
        bar = bars.get(test)
        if bar is None:
            bar = bars[test] = tqdm(total=1000, desc=test, leave=False)
        bar.n = int(1000 * min(max(fraction, 0.0), 1.0))
        bar.set_postfix_str(message, refresh=True)

    return update


def _lab(
    command: str,
    material: Material,
    *,
    quick: bool,
    seed: Optional[int],
    out: Optional[PathLike],
    resume: bool,
    threads: Optional[int],
    progress: Progress,
    confinement_mpa: Optional[Sequence[float]] = None,
    specimen: Optional[PathLike] = None,
) -> str:
    if not isinstance(material, Material):
        raise TypeError("material: expected a gbdem.Material (gbdem.preset(...) or Material.from_toml(...))")
    return _gbdem.run_lab(
        command,
        material,
        quick=quick,
        seed=seed,
        out=None if out is None else os.fspath(out),
        resume=resume,
        threads=threads,
        progress=_progress(progress),
        confinement_mpa=None if confinement_mpa is None else [float(c) for c in confinement_mpa],
        specimen=None if specimen is None else os.fspath(specimen),
    )


def ucs(
    material: Material,
    *,
    quick: bool = False,
    seed: Optional[int] = None,
    out: Optional[PathLike] = None,
    resume: bool = False,
    threads: Optional[int] = None,
    progress: Progress = None,
    specimen: Optional[PathLike] = None,
) -> Run:
    """A uniaxial compression test, as ``gbdem ucs``: a new run folder ``out`` (default
    ``runs/ucs-<material>-seed<seed>``), or with ``resume=True`` the run in ``out`` continued
    from its checkpoint. ``seed`` defaults to the material's ``genesis.seed``; ``specimen``
    reuses a specimen folder instead of a genesis."""
    return Run(_lab("ucs", material, quick=quick, seed=seed, out=out, resume=resume,
                    threads=threads, progress=progress, specimen=specimen))


def brazilian(
    material: Material,
    *,
    quick: bool = False,
    seed: Optional[int] = None,
    out: Optional[PathLike] = None,
    resume: bool = False,
    threads: Optional[int] = None,
    progress: Progress = None,
    specimen: Optional[PathLike] = None,
) -> Run:
    """A Brazilian (indirect tensile) test on the material's disc, as ``gbdem brazilian``."""
    return Run(_lab("brazilian", material, quick=quick, seed=seed, out=out, resume=resume,
                    threads=threads, progress=progress, specimen=specimen))


def triaxial(
    material: Material,
    *,
    confinement_mpa: Union[None, float, Sequence[float]] = None,
    quick: bool = False,
    seed: Optional[int] = None,
    out: Optional[PathLike] = None,
    resume: bool = False,
    threads: Optional[int] = None,
    progress: Progress = None,
    specimen: Optional[PathLike] = None,
) -> Union[Run, Series]:
    """Triaxial tests, as ``gbdem triaxial``: one confinement (a number, MPa) gives that
    test's ``Run``; a list, or ``None`` for the material's ``loading.confinement_mpa``, gives
    the ``Series`` with its Mohr–Coulomb fit."""
    single = isinstance(confinement_mpa, (int, float))
    conf = [float(confinement_mpa)] if single else confinement_mpa  # type: ignore[arg-type]
    folder = _lab("triaxial", material, quick=quick, seed=seed, out=out, resume=resume,
                  threads=threads, progress=progress, confinement_mpa=conf, specimen=specimen)
    series = Series(folder)
    return series.runs[0] if single else series


def _spec_file(spec: Union[PathLike, Mapping[str, Any]], out: Optional[PathLike], kind: str) -> str:
    if isinstance(spec, Mapping):
        if out is None:
            raise ValueError(f"a {kind} spec given as a dict needs out=<folder>")
        path = Path(os.fspath(out) + f".{kind}.toml")
        path.write_text(_to_toml(spec))
        return os.fspath(path)
    return os.fspath(spec)


def _to_toml(d: Mapping[str, Any], prefix: str = "") -> str:
    """A small TOML writer for study specs: scalars, lists, tables and arrays of tables."""
    scalars, tables, arrays = [], [], []
    for k, v in d.items():
        if isinstance(v, Mapping):
            tables.append((k, v))
        elif isinstance(v, (list, tuple)) and v and all(isinstance(x, Mapping) for x in v):
            arrays.append((k, v))
        else:
            scalars.append(f"{k} = {_toml_value(v)}")
    text = "\n".join(scalars) + ("\n" if scalars else "")
    for k, v in tables:
        name = f"{prefix}{k}"
        text += f"\n[{name}]\n" + _to_toml(v, name + ".")
    for k, v in arrays:
        name = f"{prefix}{k}"
        for item in v:
            text += f"\n[[{name}]]\n" + _to_toml(item, name + ".")
    return text


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} into a TOML spec")


def sweep(
    spec: Union[PathLike, Mapping[str, Any]],
    *,
    out: Optional[PathLike] = None,
    threads_per_case: int = 1,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Study:
    """A sweep (docs/studies.md), as ``gbdem sweep``: a spec file, or the same keys as a dict
    (written next to ``out`` as ``<out>.sweep.toml``). Finished cases are read back, so a
    repeated call continues an interrupted sweep."""
    folder = _gbdem.run_study("sweep", _spec_file(spec, out, "sweep"),
                              out=None if out is None else os.fspath(out),
                              threads_per_case=threads_per_case, threads=threads,
                              progress=_progress(progress))
    return Study(folder)


def calibrate(
    spec: Union[PathLike, Mapping[str, Any]],
    *,
    out: Optional[PathLike] = None,
    threads_per_case: int = 1,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Study:
    """A calibration (docs/studies.md), as ``gbdem calibrate``; its cache replays finished
    evaluations, so a repeated call continues it."""
    folder = _gbdem.run_study("calibration", _spec_file(spec, out, "calibrate"),
                                    out=None if out is None else os.fspath(out),
                                    threads_per_case=threads_per_case, threads=threads,
                                    progress=_progress(progress))
    return Study(folder)
