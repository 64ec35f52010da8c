"""The Python module against the CLI: same runs, same bits; errors as exceptions; arrays with
their documented dtypes and lengths.

Needs the `gbdem` binary of the same checkout (`cargo build --release`; or set GBDEM_CLI).
"""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import gbdem

REPO = Path(__file__).resolve().parents[3]
CLI = Path(os.environ.get("GBDEM_CLI", REPO / "target" / "release" / "gbdem"))

# keys of summary.json that depend on the machine, not on the run
MACHINE_KEYS = {"wall_seconds", "threads"}


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in MACHINE_KEYS}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def cli(*args):
    assert CLI.is_file(), f"{CLI} missing: build it with `cargo build --release`"
    return subprocess.run([str(CLI), *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def quick_ucs(tmp_path_factory):
    """The quick UCS of `mudstone`, seed 1, once through Python and once through the CLI."""
    root = tmp_path_factory.mktemp("ucs")
    calls = []
    run = gbdem.ucs(
        gbdem.preset("mudstone"),
        quick=True,
        seed=1,
        out=root / "py",
        threads=2,
        progress=lambda test, fraction, message: calls.append((test, fraction, message)),
    )
    done = cli("ucs", "--quick", "--seed", "1", "--threads", "1", "--quiet", "--out", str(root / "cli"))
    assert done.returncode == 0, done.stderr
    return run, root / "cli", calls


def test_quick_ucs_is_bitwise_the_cli_run(quick_ucs):
    run, cli_dir, _ = quick_ucs
    for name in ["history.csv", "cracks.csv", "ae_events.csv", "stress_strain.csv", "material.toml"]:
        assert (run.folder / name).read_bytes() == (cli_dir / name).read_bytes(), name
    cli_summary = json.loads((cli_dir / "summary.json").read_text())
    assert strip(run.summary) == strip(cli_summary)
    assert run.summary["ucs_mpa"] == cli_summary["ucs_mpa"]
    assert run.summary["ucs_mpa"] > 0


def test_run_tables_have_documented_dtypes_and_lengths(quick_ucs):
    run, _, _ = quick_ucs
    h = run.history
    rows = len((run.folder / "history.csv").read_text().splitlines()) - 1
    assert rows > 10
    assert h["step"].dtype == np.int64 and len(h["step"]) == rows
    assert h["axial_stress_mpa"].dtype == np.float64
    assert np.all(np.diff(h["step"]) > 0)
    c = run.cracks
    assert len(c["id"]) == run.summary["cracks"]["total"] > 0
    assert c["x_mm"].dtype == np.float64
    assert c["mode"].dtype.kind == "U" and set(c["mode"]) <= {"tensile", "shear"}
    ae = run.ae_events
    assert len(ae["id"]) > 0 and ae["mw"].dtype == np.float64
    reopened = gbdem.Run.open(run.folder)
    assert reopened.summary == run.summary


def test_progress_reaches_the_callback(quick_ucs):
    _, _, calls = quick_ucs
    assert calls, "no progress update"
    assert all(t == "ucs" and 0.0 <= f <= 1.0 + 1e-9 for t, f, _ in calls)


def test_an_interrupted_run_resumes_to_the_same_bits(quick_ucs, tmp_path):
    """Ctrl-C (SIGINT) stops the run with its state saved and raises KeyboardInterrupt;
    resume=True continues it to the same files as the uninterrupted run."""
    run, _, _ = quick_ucs
    out = tmp_path / "stopped"
    script = textwrap.dedent(
        f"""
        import signal
        import gbdem
        # a process started in the background inherits SIGINT ignored; Ctrl-C as a terminal has it
        signal.signal(signal.SIGINT, signal.default_int_handler)
        try:
            gbdem.ucs(gbdem.preset("mudstone"), quick=True, seed=1, out={str(out)!r}, threads=1)
        except KeyboardInterrupt:
            print("interrupted")
        """
    )
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    # Ctrl-C once the run folder exists (during the genesis): the run stops at its first
    # check, when loading starts, and saves its state there
    deadline = time.time() + 120
    while not (out / "run.json").exists() and time.time() < deadline:
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert "interrupted" in stdout, f"exit {p.returncode}; stdout {stdout!r}; stderr {stderr!r}"
    assert (out / "checkpoint.gbdem").is_file(), "no state saved"
    assert not (out / "summary.json").exists()
    resumed = gbdem.ucs(gbdem.preset("mudstone"), out=out, resume=True, threads=2)
    for name in ["history.csv", "cracks.csv", "ae_events.csv"]:
        assert (resumed.folder / name).read_bytes() == (run.folder / name).read_bytes(), name
    assert strip(resumed.summary) == strip(run.summary)


def test_specimen_arrays_and_folder_round_trip(tmp_path):
    m = gbdem.preset("mudstone").with_set({"specimen.quick.diameter_mm": 12.0,
                                           "specimen.quick.height_mm": 12.0})
    s = gbdem.Specimen.generate(m, quick=True, seed=3, threads=2)
    n = len(s)
    assert n > 100
    assert s.positions.shape == (n, 3) and s.positions.dtype == np.float64
    assert s.radii.shape == (n,) and s.radii.dtype == np.float64
    assert s.minerals.dtype == np.uint8 and s.minerals.max() < len(s.mineral_names)
    assert s.grains.dtype == np.uint32 and len(s.grains) == n
    # diameters drawn on [0.96, 1.92] mm, then scaled a little by the stress installation
    assert 0.48e-3 < s.radii.mean() < 0.96e-3 and s.radii.min() > 0.4e-3
    folder = s.save(tmp_path / "spec")
    back = gbdem.Specimen.load(folder)
    assert np.array_equal(back.positions, s.positions)
    assert np.array_equal(back.grains, s.grains)
    # the CLI writes the same specimen file for the same inputs
    done = cli("specimen", "--quick", "--seed", "3", "--threads", "1", "--quiet",
               "--set", "specimen.quick.diameter_mm=12.0", "--set", "specimen.quick.height_mm=12.0",
               "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "cli" / "specimen.gbdem").read_bytes() == (Path(folder) / "specimen.gbdem").read_bytes()


def test_a_triaxial_test_at_one_confinement(tmp_path):
    m = gbdem.preset("mudstone").with_set({"loading.max_axial_strain": 0.002,
                                           "specimen.quick.diameter_mm": 12.0,
                                           "specimen.quick.height_mm": 24.0})
    r = gbdem.triaxial(m, confinement_mpa=2.0, quick=True, seed=2, out=tmp_path / "tx", threads=2)
    assert isinstance(r, gbdem.Run)
    assert r.summary["test"] == "triaxial" and r.summary["confinement_mpa"] == 2.0
    assert r.folder.name == "sigma3_2mpa"


def test_errors_are_python_exceptions(tmp_path):
    with pytest.raises(gbdem.ConfigError) as e:
        gbdem.preset("mudstone").with_set({"genesis.porosty": 0.3})
    assert "genesis.porosty" in str(e.value)
    with pytest.raises(gbdem.ConfigError) as e:
        gbdem.preset("mudstone").with_set({"minerals.clay.pb_ten_mpa": -1.0})
    assert e.value.key == "minerals.clay.pb_ten_mpa"
    assert isinstance(e.value, ValueError)
    with pytest.raises(gbdem.ConfigError):
        gbdem.preset("granite")
    with pytest.raises(gbdem.ConfigError) as e:
        gbdem.Material.from_toml(tmp_path / "missing.toml")
    assert "missing.toml" in str(e.value)
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 3\n")
    with pytest.raises(gbdem.ConfigError):
        gbdem.Material.from_toml(bad)
    with pytest.raises(TypeError):
        gbdem.preset("mudstone").with_set({"genesis.porosity": object()})
    with pytest.raises(ValueError):
        gbdem.ucs(gbdem.preset("mudstone"), quick=True, threads=0, out=tmp_path / "t0")
    with pytest.raises(ValueError):
        gbdem.ucs(gbdem.preset("mudstone"), resume=True)
    with pytest.raises(gbdem.ConfigError):
        gbdem.Run.open(tmp_path)
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("x")
    with pytest.raises(gbdem.ConfigError):
        gbdem.ucs(gbdem.preset("mudstone"), quick=True, out=tmp_path / "full")


def test_material_text_round_trips():
    m = gbdem.preset("mudstone").with_set({"genesis.install_gap_mm": 0.01})
    text = m.to_toml()
    assert "install_gap_mm = 0.01" in text
    assert m.name == "mudstone" and m.overrides == ["genesis.install_gap_mm=0.01"]


def test_a_sweep_from_a_dict_equals_the_cli_sweep(tmp_path):
    spec = {
        "name": "tiny",
        "preset": "mudstone",
        "test": "ucs",
        "quick": True,
        "seeds": [1],
        "set": ["loading.max_axial_strain=0.002", "specimen.quick.diameter_mm=12.0",
                "specimen.quick.height_mm=24.0"],
        "parameter": [{"key": "minerals.clay.fraction", "values": [0.3, 0.6]}],
    }
    study = gbdem.sweep(spec, out=tmp_path / "py", threads=2)
    table = study.tables["sweep.csv"]
    assert list(table["minerals.clay.fraction"]) == [0.3, 0.6]
    assert table["ucs_mpa"].dtype == np.float64 and np.all(table["ucs_mpa"] > 0)
    spec_file = Path(str(tmp_path / "py") + ".sweep.toml")
    done = cli("sweep", str(spec_file), "--out", str(tmp_path / "cli"), "--threads", "2", "--quiet")
    assert done.returncode == 0, done.stderr
    for name in ["sweep.csv", "points.csv"]:
        py_t = gbdem.read_table(tmp_path / "py" / name)
        cli_t = gbdem.read_table(tmp_path / "cli" / name)
        assert list(py_t) == list(cli_t), name
        for col in py_t:
            if not any(k in col for k in MACHINE_KEYS):
                same = np.array_equal(py_t[col], cli_t[col], equal_nan=py_t[col].dtype.kind == "f")
                assert same, f"{name}: {col}"


def test_a_calibration_equals_the_cli_calibration(tmp_path):
    spec = {
        "preset": "mudstone",
        "set": ["specimen.quick.diameter_mm=12", "specimen.quick.height_mm=24",
                "loading.max_axial_strain=0.002"],
        "quick": True,
        "seeds": [1],
        "budget": 2,
        "parameter": [{"name": "stiffness", "scale": ["minerals.*.emod_gpa", "interface.emod_gpa"],
                       "min": 0.5, "max": 4.0, "start": 1.0}],
        "targets": {"young_gpa": "lab"},
    }
    study = gbdem.calibrate(spec, out=tmp_path / "py", threads=2)
    assert "calibration.json" in study.files
    spec_file = Path(str(tmp_path / "py") + ".calibrate.toml")
    done = cli("calibrate", str(spec_file), "--out", str(tmp_path / "cli"), "--threads", "2", "--quiet")
    assert done.returncode == 0, done.stderr
    for name in ["calibrated.toml", "calibration.json"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
