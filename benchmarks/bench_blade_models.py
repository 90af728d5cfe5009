"""Blade-model benchmarks (issue 7): derivation time and Floquet time per point.

Run: ``python3 benchmarks/bench_blade_models.py``. For the rigid blade (the in-run baseline)
and the elastic hingeless blade with 2 assumed modes (1 flap + 1 lag, ``elastic-1``), 4
(2 + 2, ``elastic``) and 8 (4 + 4, ``elastic-4``):

1. Derivation: the eps^2 equations of every component derived and printed into a fresh
   cache (a subprocess with an empty ``XDG_CACHE_HOME``), wall time.
2. Floquet time per point: the transition matrix and labelled modes about the propulsive trim
   at mu = 0.2 (soft-inplane hingeless frequencies omega_beta0 = 1.2, omega_xi0 = 0.7;
   default steps), warm; and the MBC modes about the hover trim in ground contact.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_seconds  # noqa: E402

from rotorbody.aero.aeroelastic_system import AeroelasticSystem  # noqa: E402
from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.stability.aeroelastic_modes import hover_modes, trim_floquet_modes  # noqa: E402
from rotorbody.trim.propulsive import (
    hover_trim,  # noqa: E402
    propulsive_trim,  # noqa: E402
)

MODELS = (
    ("rigid", "rigid"),
    ("elastic-1", "elastic, 2 modes"),
    ("elastic", "elastic, 4 modes"),
    ("elastic-4", "elastic, 8 modes"),
)
ROOT = Path(__file__).resolve().parents[1]


def derivation_seconds(model: str) -> float:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, ROTORBODY_CACHE=cache, PYTHONPATH=str(ROOT))
        code = f"from rotorbody.model.codegen import load_model; load_model({model!r}, 'eps2')"
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, env=env)
        return time.perf_counter() - start


def main() -> None:
    p = RotorBodyParameters(flap_frequency=1.2, lag_frequency=0.7)
    flight = p.replace(advance_ratio=0.2)
    rows = []
    for model, label in MODELS:
        derive = derivation_seconds(model)
        hover_system = AeroelasticSystem(p, "ground", blade_model=model)
        hover = hover_trim(hover_system)
        t_hover = median_seconds(lambda s=hover_system, h=hover: hover_modes(s, h), 5)
        system = AeroelasticSystem(flight, "air", blade_model=model)
        trim = propulsive_trim(flight, blade_model=model)
        t_floquet = median_seconds(lambda s=system, t=trim: trim_floquet_modes(s, t), 3)
        t_trim = median_seconds(lambda m=model: propulsive_trim(flight, blade_model=m), 1)
        rows.append((label, derive, t_hover, t_floquet, t_trim))
    base = rows[0]
    print("model              derivation  hover MBC point  Floquet point mu 0.2  trim mu 0.2")
    for label, derive, t_hover, t_floquet, t_trim in rows:
        print(
            f"{label:18s} {derive:7.1f} s   {t_hover * 1e3:7.1f} ms ({t_hover / base[2]:4.1f}x)"
            f"   {t_floquet * 1e3:7.1f} ms ({t_floquet / base[3]:4.1f}x)"
            f"   {t_trim:5.2f} s ({t_trim / base[4]:4.1f}x)"
        )


if __name__ == "__main__":
    main()
