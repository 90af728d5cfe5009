"""Refactors change no number: the JSON of the ``rotorbody`` commands at varied points.

Record the outputs of ``rotorbody modes``, ``trim``, ``loads`` and ``compare`` at the points
below (in vacuo, hover with thrust, forward flight, the translating hub, Hammond's rotor, each
blade model), then compare a later record against it, every number to a tolerance::

    python3 benchmarks/refactor_check.py record before.json     # on the old commit
    python3 benchmarks/refactor_check.py record after.json      # on the new one
    python3 benchmarks/refactor_check.py compare before.json after.json [--tol 1e-12]

``compare`` prints the largest difference per point and exits 1 if any exceeds the tolerance
(relative to max(1, |value|)), or if a point's structure (keys, labels, lengths) changed. A
mode's ``damping_ratio`` -Re s / |s| is compared only where |s| > 1e-9: at a neutral rigid-body
mode (s = 0 to round-off, e.g. the free body's roll in flight) it is the sign of the round-off.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys

from rotorbody.cli import main

# (name, argv): every analysis, condition and blade model the CLI offers
POINTS: list[tuple[str, list[str]]] = [
    ("modes in vacuo ground", ["modes", "--set", "lock_number=0"]),
    (
        "modes in vacuo clamped exact, elements",
        ["modes", "--condition", "clamped", "--ordering", "exact", "--set", "lock_number=0",
         "--set", "interblade_stiffness=0.4", "--set", "interblade_damping=0.02"],
    ),
    ("modes hover ground", ["modes", "--set", "interblade_stiffness=0.4"]),
    ("modes hover air floquet", ["modes", "--condition", "air", "--method", "floquet"]),
    ("modes forward flight mu 0.2", ["modes", "--condition", "air", "--set", "advance_ratio=0.2"]),
    (
        "modes hammond hub one damper",
        ["modes", "--preset", "hammond1974", "--condition", "hub", "--set", "rotor_speed=25",
         "--set", "blade[1].lag_damper=0"],
    ),
    (
        "modes elastic-hinged hover",
        ["modes", "--set", "blade_model=elastic-hinged", "--set", "interblade_stiffness=0.3"],
    ),
    (
        "modes elastic in vacuo",
        ["modes", "--set", "blade_model=elastic", "--set", "lock_number=0",
         "--set", "flap_frequency=1.15", "--set", "lag_frequency=0.7"],
    ),
    ("trim hover ground", ["trim"]),
    ("trim hover uniform inflow", ["trim", "--inflow", "uniform", "--set", "blade_loading=0.06"]),
    ("trim forward flight mu 0.2", ["trim", "--condition", "air", "--set", "advance_ratio=0.2"]),
    ("loads mu 0.2", ["loads", "--set", "advance_ratio=0.2"]),
    ("compare ground", ["compare", "--set", "interblade_stiffness=0.4"]),
    ("compare hub", ["compare", "--condition", "hub"]),
]


def record(path: str) -> None:
    out = {}
    for name, argv in POINTS:
        buffer = io.StringIO()
        with contextlib.redirect_stdout(buffer):
            try:
                status = main([*argv, "--json"])
            except SystemExit as stop:
                status = stop.code
        text = buffer.getvalue()
        out[name] = {"argv": argv, "status": status, "output": json.loads(text) if text else None}
        print(f"{name}: exit {status}", file=sys.stderr)
    with open(path, "w") as f:
        json.dump(out, f, indent=1)


def _walk(a, b, where, worst):
    """Largest relative difference between two JSON values; raises on a structural change."""
    if isinstance(a, dict):
        if {"frequency", "real", "damping_ratio"} <= set(a) and isinstance(b, dict):
            if abs(complex(a["real"], a["frequency"])) <= 1e-9:  # ill-defined ratio (doc)
                a = {k: v for k, v in a.items() if k != "damping_ratio"}
                b = {k: v for k, v in b.items() if k != "damping_ratio"}
        if not isinstance(b, dict) or set(a) != set(b):
            other = sorted(b) if isinstance(b, dict) else b
            raise ValueError(f"{where}: keys differ {sorted(a)} vs {other}")
        for k in a:
            worst = _walk(a[k], b[k], f"{where}.{k}", worst)
        return worst
    if isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            raise ValueError(f"{where}: lengths differ")
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            worst = _walk(x, y, f"{where}[{i}]", worst)
        return worst
    if isinstance(a, bool) or not isinstance(a, int | float):
        if a != b:
            raise ValueError(f"{where}: {a!r} vs {b!r}")
        return worst
    if a is None or b is None:
        if a != b:
            raise ValueError(f"{where}: {a!r} vs {b!r}")
        return worst
    difference = abs(a - b) / max(1.0, abs(a))
    return max(worst, (difference, where)) if difference > worst[0] else worst


def compare(before: str, after: str, tol: float) -> int:
    with open(before) as f:
        old = json.load(f)
    with open(after) as f:
        new = json.load(f)
    failed = False
    for name in old:
        try:
            worst = _walk(old[name], new.get(name), name, (0.0, ""))
            ok = worst[0] <= tol
            print(f"{'ok ' if ok else 'BAD'} {name}: largest difference {worst[0]:.2e} {worst[1]}")
        except ValueError as error:
            ok = False
            print(f"BAD {name}: {error}")
        failed |= not ok
    return 1 if failed else 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    r = commands.add_parser("record")
    r.add_argument("path")
    c = commands.add_parser("compare")
    c.add_argument("before")
    c.add_argument("after")
    c.add_argument("--tol", type=float, default=1e-12)
    args = parser.parse_args()
    if args.command == "record":
        record(args.path)
    else:
        sys.exit(compare(args.before, args.after, args.tol))
