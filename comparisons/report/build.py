"""Build the comparison report: run the figure modules, cache their data, write the documents.

``build_report(out)`` writes into ``out``:

* ``report.html`` (self-contained: figures embedded as PNG data) and ``report.md`` (its twin,
  linking ``figures/*.png``);
* ``figures/NAME.png`` and ``data/NAME.nc`` (NetCDF, the parameters as attributes);
* ``claims.json``: a list of ``{"claim", "figure", "quantity", "value", "verdict",
  "explanation"}``;
* ``manifest.json``: per figure its parameters, cache key and run time; package versions, the
  git commit, the options.

Data are reused when ``data/NAME.nc`` carries the same cache key: a hash of the figure's name,
the quick flag, its parameters, the figure module's source, the derived model's hash and the
package version; ``force`` recomputes. Every file is written atomically (a temporary file,
then a rename).
"""

from __future__ import annotations

import base64
import hashlib
import html
import inspect
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from importlib import metadata
from pathlib import Path

import xarray as xr

from analytic.params import RotorBodyParameters
from comparisons.report.figures import registry

PACKAGES = ("rotorbody", "numpy", "scipy", "sympy", "exudyn", "xarray", "matplotlib")


def _publish(temporary: str, path: Path) -> None:
    """Move a finished temporary file into place, with the user's umask (mkstemp's 0600 would
    hide a shared report from colleagues)."""
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(temporary, 0o666 & ~mask)
    os.replace(temporary, path)


def _atomic_write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        _publish(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _model_version(blade_model: str = "rigid") -> str:
    from analytic.blades.base import get_blade_model
    from analytic.codegen import model_hash

    model = get_blade_model(blade_model)
    return "-".join(model_hash(model, ordering)[:12] for ordering in ("eps2", "exact"))


def _cache_key(module, base: RotorBodyParameters, quick: bool, model_version: str) -> str:
    parameters = json.dumps(base.as_dict(), sort_keys=True)
    parts = [
        module.NAME,
        str(quick),
        parameters,
        inspect.getsource(module),
        model_version,
        metadata.version("rotorbody"),
    ]
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


def _dataset(
    module, base: RotorBodyParameters, path: Path, key: str, quick: bool, force: bool
) -> tuple[xr.Dataset, bool]:
    if path.exists() and not force:
        cached = xr.load_dataset(path, engine="scipy")
        if cached.attrs.get("cache_key") == key:
            return cached, True
    ds = module.compute(base, quick=quick)
    ds.attrs["cache_key"] = key
    ds.attrs["figure"] = module.NAME
    ds.attrs["quick"] = int(quick)
    handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".nc")
    os.close(handle)
    try:
        ds.to_netcdf(temporary, engine="scipy")
        _publish(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return ds, False


def _git_commit() -> str:
    root = Path(__file__).resolve().parents[2]
    try:
        out = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        )
        return out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def build_report(
    out: str | Path = "rotorbody-report",
    quick: bool = False,
    only: Sequence[str] | None = None,
    force: bool = False,
    progress: Callable[[str], None] | None = None,
    blade_model: str = "rigid",
) -> Path:
    """Run the figures (all, or ``only`` their names) and write the report into ``out``.

    ``blade_model``: the analytic blade model of every figure (docs/blade-models.md); the
    figures that need the multibody model (rigid blade only) are skipped for another one.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    say = progress or (lambda message: print(message, file=sys.stderr, flush=True))
    figures = registry()
    names = list(figures) if not only else list(only)
    unknown = [n for n in names if n not in figures]
    if unknown:
        raise ValueError(f"unknown figure(s) {', '.join(unknown)}: valid are {', '.join(figures)}")
    out = Path(out)
    (out / "data").mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    version = _model_version(blade_model)  # ValueError naming the valid models
    base = RotorBodyParameters(blade_model=blade_model)  # the paper's Table 1
    sections, all_claims, manifest_figures = [], [], {}
    start = time.perf_counter()
    for index, name in enumerate(names, 1):
        module = figures[name]
        t0 = time.perf_counter()
        if blade_model != "rigid" and getattr(module, "RIGID_ONLY", False):
            say(f"[{index}/{len(names)}] {name}: skipped (needs the rigid blade: {blade_model})")
            manifest_figures[name] = {"title": module.TITLE, "skipped": "rigid blade only"}
            continue
        say(f"[{index}/{len(names)}] {name}: {module.TITLE} ...")
        key = _cache_key(module, base, quick, version)
        ds, cached = _dataset(module, base, out / "data" / f"{name}.nc", key, quick, force)
        fig = module.plot(ds)
        png = out / "figures" / f"{name}.png"
        handle, temporary = tempfile.mkstemp(dir=png.parent, suffix=".png")
        os.close(handle)
        fig.savefig(temporary, dpi=110)
        _publish(temporary, png)
        plt.close(fig)
        claims = module.claims(ds)
        all_claims += claims
        seconds = time.perf_counter() - t0
        say(
            f"[{index}/{len(names)}] {name}: {'cached' if cached else 'computed'} "
            f"in {seconds:.1f} s, {len(claims)} claims"
        )
        manifest_figures[name] = {
            "title": module.TITLE,
            "parameters": json.loads(ds.attrs.get("parameters", "{}")),
            "cache_key": key,
            "cached": cached,
            "seconds": round(seconds, 3),
        }
        sections.append((module, ds, png, claims))
    claims_json = [c.to_dict() for c in all_claims]
    _atomic_write(out / "claims.json", json.dumps(claims_json, indent=2).encode())
    manifest = {
        "options": {"quick": quick, "only": names, "force": force, "blade_model": blade_model},
        "git_commit": _git_commit(),
        "model_version": version,
        "packages": {p: _version(p) for p in PACKAGES},
        "python": sys.version.split()[0],
        "figures": manifest_figures,
        "seconds": round(time.perf_counter() - start, 3),
    }
    _atomic_write(out / "manifest.json", json.dumps(manifest, indent=2).encode())
    _atomic_write(out / "report.md", _markdown(sections, all_claims, manifest).encode())
    _atomic_write(out / "report.html", _html(sections, all_claims, manifest).encode())
    say(f"report written to {out / 'report.html'} ({manifest['seconds']:.1f} s)")
    return out / "report.html"


def _version(package: str) -> str:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return "not installed"


_INTRO = (
    "The paper's figures regenerated from the analytic model (SymPy-derived reduced-order "
    "equations), the Exudyn multibody model overlaid where it applies, and every checkable "
    "claim of the paper with the value computed here. Normalisation: CONVENTIONS.md "
    "(frequencies and exponents per rev, moments per I_b Omega^2)."
)


def _blade_line(manifest) -> str:
    model = manifest["options"]["blade_model"]
    skipped = [n for n, f in manifest["figures"].items() if "skipped" in f]
    line = f"Blade model: {model}" + (" (the paper's)." if model == "rigid" else ".")
    if skipped:
        line += f" Skipped (the multibody model has the rigid blade only): {', '.join(skipped)}."
    return line


def _claims_rows(claims) -> list[list[str]]:
    return [[c.claim, c.figure, c.quantity, c.value, c.verdict, c.explanation] for c in claims]


def _markdown(sections, claims, manifest) -> str:
    lines = ["# rotorbody comparison report", "", _INTRO, "", _blade_line(manifest), ""]
    if manifest["options"]["quick"]:
        lines += ["*Quick run: coarse sweeps, fewer cases.*", ""]
    lines += [
        "## Claims",
        "",
        "| claim | figure | quantity | value | verdict | explanation |",
        "|---|---|---|---|---|---|",
    ]
    for row in _claims_rows(claims):
        lines.append("| " + " | ".join(cell.replace("|", "/") for cell in row) + " |")
    lines.append("")
    for module, _, png, _ in sections:
        lines += [
            f"## {module.TITLE}",
            "",
            (module.__doc__ or "").strip().split("\n\n")[0],
            "",
            f"![{module.NAME}](figures/{png.name})",
            "",
        ]
    lines += [
        "## Manifest",
        "",
        f"git commit `{manifest['git_commit']}`, model "
        f"`{manifest['model_version']}`, total {manifest['seconds']:.1f} s; packages: "
        + ", ".join(f"{k} {v}" for k, v in manifest["packages"].items()),
        "",
    ]
    return "\n".join(lines)


def _html(sections, claims, manifest) -> str:
    e = html.escape
    rows = "".join(
        "<tr>"
        + "".join(
            f"<td class='{e(row[4]).replace(' ', '-')}'>{e(cell)}</td>"
            if i == 4
            else f"<td>{e(cell)}</td>"
            for i, cell in enumerate(row)
        )
        + "</tr>"
        for row in _claims_rows(claims)
    )
    body = [
        "<h1>rotorbody comparison report</h1>",
        f"<p>{e(_INTRO)}</p>",
        f"<p>{e(_blade_line(manifest))}</p>",
        "<p><em>Quick run: coarse sweeps, fewer cases.</em></p>"
        if manifest["options"]["quick"]
        else "",
        "<h2>Claims</h2><table><tr><th>claim</th><th>figure</th><th>quantity</th>"
        f"<th>value</th><th>verdict</th><th>explanation</th></tr>{rows}</table>",
    ]
    for module, _, png, _ in sections:
        data = base64.b64encode(png.read_bytes()).decode()
        text = (module.__doc__ or "").strip().split("\n\n")[0]
        body.append(
            f"<h2>{e(module.TITLE)}</h2><p>{e(text)}</p>"
            f"<img alt='{e(module.NAME)}' src='data:image/png;base64,{data}'>"
        )
    body.append(
        f"<h2>Manifest</h2><p>git commit <code>{e(manifest['git_commit'])}</code>, model "
        f"<code>{e(manifest['model_version'])}</code>, total {manifest['seconds']:.1f} s; "
        + e(", ".join(f"{k} {v}" for k, v in manifest["packages"].items()))
        + "</p>"
    )
    style = (
        "body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}"
        "table{border-collapse:collapse;font-size:0.9em}td,th{border:1px solid #ccc;"
        "padding:4px;vertical-align:top}img{max-width:100%}.reproduced{background:#dfd}"
        ".partly{background:#ffd}.not-reproduced{background:#fdd}"
    )
    return (
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>rotorbody report</title>"
        f"<style>{style}</style></head><body>" + "".join(body) + "</body></html>"
    )
