"""A small clay sweep from Python, in the style of the paper's Fig. 7: the quick UCS at four
clay fractions (one seed each, about 3 minutes on 2 cores), then UCS against clay fraction with
matplotlib. It uses the calibrated preset `mudstone-lab`, whose UCS falls with the clay
fraction (docs/fidelity.md); at the paper's parameters (`mudstone`) it hardly changes.

    pip install ./crates/gbdem-py matplotlib
    python examples/python/clay_sweep.py runs/py-clay

Run it again after an interruption: finished cases are read back.
"""

import sys
from pathlib import Path

import numpy as np

import gbdem

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/py-clay")

study = gbdem.sweep(
    {
        "name": "clay-py",
        "preset": "mudstone-lab",
        "test": "ucs",
        "quick": True,
        "seeds": [1],
        "parameter": [
            {
                "key": "minerals.clay.fraction",
                "values": [0.15, 0.35, 0.55, 0.75],
                "label": "clay fraction h",
            }
        ],
        "fit": {"degree": 1, "columns": ["ucs_mpa"]},
    },
    out=out,
    threads_per_case=1,
    progress=True,
)

# one row per case: the swept value and the case's summary values
cases = study.tables["sweep.csv"]
clay = cases["minerals.clay.fraction"]
ucs = cases["ucs_mpa"]
order = np.argsort(clay)
for h, u in zip(clay[order], ucs[order]):
    print(f"clay fraction {h:.2f}: UCS {u:.2f} MPa")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure")
else:
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(clay[order], ucs[order], "o-", color="#1f77b4")
    ax.set_xlabel("clay fraction h (–)")
    ax.set_ylabel("UCS (MPa)")
    ax.set_title("mudstone-lab, quick specimen, seed 1")
    fig.tight_layout()
    fig.savefig(out / "ucs_vs_clay.png", dpi=150)
    print(f"figure: {out / 'ucs_vs_clay.png'}")
