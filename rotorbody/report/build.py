"""Build the comparison report: run the figure modules, cache their data, write the documents.

``build_report(out)`` writes into ``out``:

* ``report.html`` (self-contained: figures embedded as PNG data) and ``report.md`` (its twin,
  linking ``figures/*.png``);
* ``figures/NAME.png`` and ``data/NAME.nc`` (NetCDF, the parameters as attributes);
* ``claims.json``: a list of ``{"claim", "figure", "quantity", "value", "verdict",
  "explanation", "source"}`` (source: the data file, variables and selection of the value);
* ``manifest.json``: per figure its parameters, cache key and run time; package versions, the
  git commit, the options.

Data are reused when ``data/NAME.nc`` carries the same cache key: a hash of the figure's name,
the quick flag, its parameters, the figure module's source, the derived model's hash and the
package version; ``force`` recomputes, and an unreadable file is recomputed with a notice.
The report shows every figure whose data are present and current, so ``only`` adds to an
earlier report. Under faults (docs/reliability.md): every file is written atomically (a
temporary ``.NAME.XXXX.tmp``, then a rename) and the temporaries a killed run left are removed
by the next; the manifest is rewritten after every figure; ``out/.lock`` (an advisory lock
held for the run) refuses a second report into the same folder; the sweeps run on Dask
workers that die with the report (:mod:`rotorbody.report.figures._parallel`).
"""

from __future__ import annotations

import base64
import contextlib
import dataclasses
import hashlib
import html
import inspect
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from importlib import metadata
from pathlib import Path

import xarray as xr

from rotorbody.locks import exclusive
from rotorbody.model.compiled import selected_backend
from rotorbody.model.params import RotorBodyParameters
from rotorbody.provenance import code_version
from rotorbody.report.claims import VERDICTS
from rotorbody.report.figures import registry
from rotorbody.report.figures._describe import describe
from rotorbody.report.figures._parallel import dask_session, tasks_kept_in

__all__ = ["ReportBusy", "build_report"]

PACKAGES = ("rotorbody", "numpy", "scipy", "sympy", "exudyn", "xarray", "matplotlib")


@contextlib.contextmanager
def _replacing(path: Path) -> Iterator[str]:
    """Write ``path`` atomically: yield a new temporary ``.NAME.XXXX.tmp`` beside it (the
    pattern :func:`_remove_temporaries` recognises as left by a killed run), then move it into
    place with the user's umask (mkstemp's 0600 would hide a shared report from colleagues);
    on failure the temporary is removed and ``path`` untouched."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    try:
        yield temporary
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(temporary, 0o666 & ~mask)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _atomic_write(path: Path, data: bytes) -> None:
    with _replacing(path) as temporary, open(temporary, "wb") as stream:
        stream.write(data)


def _model_version(blade_model: str = "rigid") -> str:
    from rotorbody.model.blades.base import get_blade_model
    from rotorbody.model.codegen import model_hash

    model = get_blade_model(blade_model)
    return "-".join(model_hash(model, ordering)[:12] for ordering in ("eps2", "exact"))


def _cache_key(
    module, base: RotorBodyParameters, quick: bool, model_version: str, code: str
) -> str:
    parameters = json.dumps(base.as_dict(), sort_keys=True)
    parts = [
        module.NAME,
        str(quick),
        parameters,
        inspect.getsource(module),
        model_version,
        metadata.version("rotorbody"),
        code,
    ]
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


def _remove_temporaries(out: Path) -> list[Path]:
    """Delete the temporary files a killed run left in ``out`` (called under the output lock,
    so none of them belongs to a running report). ``tmp*.nc``/``tmp*.png``: older versions'
    names."""
    stale: list[Path] = []
    for folder in (out, out / "data", out / "figures"):
        for pattern in (".*.tmp", "tmp*.nc", "tmp*.png"):
            stale += folder.glob(pattern)
    for path in stale:
        path.unlink(missing_ok=True)
    return stale


def _cached(path: Path, key: str, say: Callable[[str], None]) -> xr.Dataset | None:
    """The dataset at ``path`` if it is readable and carries ``key``; an unreadable file
    (truncated, empty, not NetCDF) is reported in one line and recomputed."""
    if not path.exists():
        return None
    try:
        cached = xr.load_dataset(path, engine="scipy")
    except Exception as error:  # noqa: BLE001 - any decoder failure means "recompute"
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        say(f"{path} is unreadable ({reason}): computing it again")
        return None
    return cached if cached.attrs.get("cache_key") == key else None


def _dataset(
    module, base: RotorBodyParameters, path: Path, key: str, quick: bool, force: bool, say
) -> tuple[xr.Dataset, bool]:
    cached = None if force else _cached(path, key, say)
    if cached is not None:
        return cached, True
    # the points finished so far, kept until the figure's data are written: a run killed
    # midway resumes from them (the key names the parameters, options, sources and model)
    points = path.parent.parent / ".points" / f"{module.NAME}-{key[:16]}"
    if force:
        shutil.rmtree(points, ignore_errors=True)
    for stale in points.parent.glob(f"{module.NAME}-*"):  # another key's: not this run's
        if stale != points:
            shutil.rmtree(stale, ignore_errors=True)
    with tasks_kept_in(points) as kept:
        ds = describe(module.compute(base, quick=quick), getattr(module, "DESCRIPTIONS", {}))
    if kept.found:
        say(f"  resumed {kept.found} point(s) computed by an interrupted run")
    ds.attrs["cache_key"] = key
    ds.attrs["figure"] = module.NAME
    ds.attrs["quick"] = int(quick)
    with _replacing(path) as temporary:
        ds.to_netcdf(temporary, engine="scipy")
    shutil.rmtree(points, ignore_errors=True)
    return ds, False


class ReportBusy(OSError):
    """Another report is writing into the same output directory.

    Examples
    --------
    >>> from rotorbody.report.build import ReportBusy
    >>> issubclass(ReportBusy, OSError)  # the CLI's exit 2, with the holder's process
    True
    """


def _output_lock(out: Path):
    """Hold ``out/.lock`` for the whole run: a second report into the same directory is
    refused at once (the first would otherwise be overwritten by whichever finishes last)."""

    def busy(owner: str) -> ReportBusy:
        return ReportBusy(
            f"--out {out} is in use by another report (process {owner}): wait for it to "
            "finish or choose another --out"
        )

    return exclusive(out / ".lock", busy)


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

    The report shows every figure whose data in ``out/data`` are present and current for these
    options, so ``only`` adds to an earlier report instead of replacing it; the manifest is
    rewritten after every figure.

    Parameters
    ----------
    out : str or Path, default "rotorbody-report"
        The output directory.
    quick, force : bool, default False
        Coarser sweeps (the CLI's ``--quick``); recompute the data even where cached.
    only : sequence of str, optional
        The figures' names (``fig5-7``, ``cross-models``...).
    progress : callable, optional
        Receives the progress lines (each figure's start and its result, then the report's
        path); default the standard error.
    blade_model : str, default "rigid"
        The analytic blade model of every figure (docs/blade-models.md); the figures that need
        the multibody model (rigid blade only) are skipped for another one.

    Returns
    -------
    Path
        The report's HTML file.

    Raises
    ------
    ReportBusy
        A second report into the same ``out`` while this one runs.

    Examples
    --------
    >>> import tempfile
    >>> from rotorbody.report.build import build_report
    >>> html = build_report(tempfile.mkdtemp(), quick=True, only=["structural-coupling"],
    ...                     progress=lambda line: None)
    >>> html.name, (html.parent / "claims.json").exists()
    ('report.html', True)
    """
    import matplotlib

    matplotlib.use("Agg")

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
    options = {"quick": quick, "only": names, "force": force, "blade_model": blade_model}
    with _output_lock(out), dask_session():
        stale = _remove_temporaries(out)
        if stale:
            say(f"removed {len(stale)} temporary file(s) left in {out} by an interrupted run")
        start = time.perf_counter()
        code = code_version()  # the sources read once for every figure's key
        keys = {n: _cache_key(m, base, quick, version, code) for n, m in figures.items()}
        sections = _kept_sections(out, figures, names, keys, blade_model)
        manifest = _manifest(options, version, _previous_entries(out, sections))
        for index, name in enumerate(names, 1):
            tag = f"[{index}/{len(names)}] {name}"
            entry, section = _figure(out, figures[name], base, keys[name], options, tag, say)
            manifest["figures"][name] = entry
            if section is not None:
                sections[name] = section
            manifest["seconds"] = round(time.perf_counter() - start, 3)
            _atomic_write(out / "manifest.json", json.dumps(manifest, indent=2).encode())
        return _write_documents(out, figures, sections, manifest, say)


def _figure(out: Path, module, base, key: str, options: dict, tag: str, say):
    """Compute (or reuse) one figure's data, draw it and evaluate its claims: its manifest
    entry and its report section (None when skipped)."""
    if options["blade_model"] != "rigid" and getattr(module, "RIGID_ONLY", False):
        say(f"{tag}: skipped (needs the rigid blade: {options['blade_model']})")
        return {"title": module.TITLE, "skipped": "rigid blade only"}, None
    say(f"{tag}: {module.TITLE} ...")
    t0 = time.perf_counter()
    path = out / "data" / f"{module.NAME}.nc"
    ds, cached = _dataset(module, base, path, key, options["quick"], options["force"], say)
    png = _draw(module, ds, out)
    claims = _sourced(module, ds)
    seconds = time.perf_counter() - t0
    say(f"{tag}: {'cached' if cached else 'computed'} in {seconds:.1f} s, {len(claims)} claims")
    entry = {
        "title": module.TITLE,
        "parameters": json.loads(ds.attrs.get("parameters", "{}")),
        "cache_key": key,
        "cached": cached,
        "seconds": round(seconds, 3),
    }
    return entry, (module, ds, png, claims)


def _draw(module, ds: xr.Dataset, out: Path) -> Path:
    import matplotlib.pyplot as plt

    fig = module.plot(ds)
    png = out / "figures" / f"{module.NAME}.png"
    try:
        with _replacing(png) as temporary:
            fig.savefig(temporary, dpi=110, format="png")
    finally:
        plt.close(fig)
    return png


def _kept_sections(out: Path, figures: dict, names: list, keys: dict, blade_model: str) -> dict:
    """The sections of the figures not run now whose data and picture in ``out`` are current
    (the same cache key: the same options, parameters, sources and model)."""
    kept = {}
    for name, module in figures.items():
        png = out / "figures" / f"{name}.png"
        if name in names or not png.exists():
            continue
        if blade_model != "rigid" and getattr(module, "RIGID_ONLY", False):
            continue
        ds = _cached(out / "data" / f"{name}.nc", keys[name], lambda message: None)
        if ds is not None:
            kept[name] = (module, ds, png, _sourced(module, ds))
    return kept


def _previous_entries(out: Path, sections: dict) -> dict:
    """The earlier manifest's entries of the kept figures (a fresh entry when the earlier
    manifest is missing or unreadable)."""
    try:
        previous = json.loads((out / "manifest.json").read_text())["figures"]
    except (OSError, ValueError, KeyError, TypeError):
        previous = {}
    entries = {}
    for name, (module, ds, _, _) in sections.items():
        entry = previous.get(name) if isinstance(previous, dict) else None
        if not isinstance(entry, dict) or entry.get("cache_key") != ds.attrs.get("cache_key"):
            entry = {"title": module.TITLE, "cache_key": ds.attrs.get("cache_key")}
        entries[name] = {**entry, "kept": True}
    return entries


def _sourced(module, ds) -> list:
    """The figure's claims, each source prefixed with the data file it is read from."""
    return [
        dataclasses.replace(c, source=f"data/{module.NAME}.nc: {c.source}")
        for c in module.claims(ds)
    ]


def _manifest(options: dict, version: str, figures: dict) -> dict:
    return {
        "options": options,
        "git_commit": _git_commit(),
        "model_version": version,
        "packages": {p: _version(p) for p in PACKAGES},
        "python": sys.version.split()[0],
        "backend": selected_backend(),  # the generated equations: compiled or NumPy code
        "figures": figures,
        "seconds": 0.0,
    }


def _write_documents(out: Path, figures: dict, sections: dict, manifest: dict, say) -> Path:
    """claims.json, the manifest, report.md and report.html, the figures in registry order."""
    ordered = [sections[name] for name in figures if name in sections]
    order = list(figures)
    manifest["figures"] = dict(
        sorted(manifest["figures"].items(), key=lambda item: order.index(item[0]))
    )
    all_claims = [claim for section in ordered for claim in section[3]]
    claims_json = [c.to_dict() for c in all_claims]
    _atomic_write(out / "claims.json", json.dumps(claims_json, indent=2).encode())
    _atomic_write(out / "manifest.json", json.dumps(manifest, indent=2).encode())
    _atomic_write(out / "report.md", _markdown(ordered, all_claims, manifest).encode())
    _atomic_write(out / "report.html", _html(ordered, all_claims, manifest).encode())
    say(f"report written to {out / 'report.html'} ({manifest['seconds']:.1f} s)")
    return out / "report.html"


def _version(package: str) -> str:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return "not installed"


_INTRO = (
    "This report regenerates the figures of the paper Response, Loads, and Stability of "
    "Interconnected Rotor-Body Systems from the analytic model (reduced-order equations "
    "derived with SymPy), overlays the Exudyn multibody model where it applies, and gives "
    "every checkable claim of the paper with the value computed here and its verdict. The "
    "definitions below hold throughout."
)

DEFINITIONS = (
    (
        "Normalisation",
        "lengths per rotor radius R; time per the nominal rotor speed Omega "
        "(azimuth psi = Omega t); inertias per the blade's flap inertia I_b about its hinge; "
        "moments per I_b Omega^2; the interblade element force per rho pi R^4 Omega^2 (the "
        "paper's nomenclature). omega_h^2 = K_IB h^2 / (I_b Omega^2); zeta_IB is a fraction of "
        "critical on the nonrotating lag frequency, C_IB h^2 / (I_b Omega) = 2 zeta_IB "
        "omega_xi0 (with the hinge at the centre, e = 0, as in Table 1).",
    ),
    (
        "Parameters",
        "the paper's Table 1; where it is silent: the uniform rigid blade (its mass and first "
        "moment about the hinge), no root dampers (zeta_beta = zeta_xi = 0), I_zz = I_xx + "
        "I_yy, the fuselage inertias and ground springs of the fuselage alone, 3 Peters-He "
        "inflow states, 8 Gauss points along the span, 24 steps per rev in the forward-flight "
        "trims. A rotor-speed sweep (Figs. 5-7) keeps the springs and C_T = 0.008 at the "
        "actual speed.",
    ),
    (
        "Conditions",
        "ground contact: the body pitching and rolling on its ground springs about the hover "
        "trim (C_T = 0.008); in flight (air): the body free, about the hover trim or, at an "
        "advance ratio mu > 0, the propulsive trim (forces and c.g. moments balanced over a "
        "revolution, a periodic state). eps^2 equations: the paper's, to second order in the "
        "small angles and rates; exact equations: every term.",
    ),
    (
        "Per rev",
        "frequencies and characteristic exponents are divided by the nominal Omega, "
        "also where the rotor turns at another speed Omega_R (Figs. 5-7); fixed-frame "
        "frequencies unless a text says rotating.",
    ),
    (
        "Re s and damping",
        "s is a mode's characteristic exponent (an eigenvalue about the hover "
        "trim; about the periodic forward-flight trim a Floquet exponent, whose frequency is "
        "known up to whole multiples of the rotor speed and is taken from the periodic "
        "eigenvector's dominant harmonic, then along a sweep by continuity). Re s < 0 is stable, "
        "Re s > 0 unstable; the paper's 'damping' of a mode is -Re s, so 'more damping' is a "
        "lower Re s and 'a dip in damping' a local maximum of Re s. The damping ratio is "
        "-Re s / |s|.",
    ),
    (
        "Mode names",
        "a root is named after its dominant content: the participation of the "
        "multiblade coordinates (collective, regressive, progressive, differential), the body's "
        "pitch and roll and the inflow states in it. A name agrees with a root when the named "
        "content is at least a third of the largest. A curve follows one mode by continuity "
        "from omega_h = 1 and is broken (not drawn, never joined) where its root is not that "
        "mode or where two roots meet on the real axis; where two modes veer and exchange "
        "their character, the curve goes on along the root that now carries it, as a new line. "
        "The free body's neutral attitude roots (0 without gravity) are no damping and are not "
        "drawn. Twins: '(overdamped)' a second real root, '(2)' a second root of the same "
        "content.",
    ),
    (
        "Signs",
        "lag positive in lead (the direction of rotation), flap positive up; body pitch "
        "positive lifting the psi = 0 side (aft, over the tail: nose down, the attitude of "
        "forward flight), roll positive lifting the advancing (psi = 90 deg) side; root "
        "moments positive with their angle; element force positive in tension.",
    ),
    (
        "Verdicts",
        "a claim is split into its stated parts, each tested on the values with a "
        "stated tolerance: reproduced (every part holds), partly (some hold, some do not), not "
        "reproduced (none holds), not checked (the quick run lacks the values).",
    ),
)
"""The report's definitions block: what a reader of the report alone needs to read it."""


def _blade_line(manifest) -> str:
    model = manifest["options"]["blade_model"]
    skipped = [n for n, f in manifest["figures"].items() if "skipped" in f]
    line = f"Blade model: {model}" + (" (the paper's)." if model == "rigid" else ".")
    if skipped:
        line += f" Skipped (the multibody model has the rigid blade only): {', '.join(skipped)}."
    return line


def _claims_rows(claims) -> list[list[str]]:
    return [
        [c.claim, c.figure, c.quantity, c.value, c.verdict, c.explanation, c.source] for c in claims
    ]


def section_text(module, ds: xr.Dataset) -> str:
    """A figure's words in the report: its ``summary(ds)`` (what is shown, what agrees with
    the paper, what differs and why), then the values with no result and their causes, and
    how many points its curves leave undrawn."""
    summary = getattr(module, "summary", None)
    text = summary(ds) if summary else (module.__doc__ or "").strip().split("\n\n")[0]
    failed = [line for line in ds.attrs.get("failures", "").splitlines() if line.strip()]
    if failed:
        text += (
            " Values with no result (red crosses in the figure): "
            + "; ".join(_failure_text(line) for line in failed)
            + " (the data's failures attribute has each message)."
        )
    counts = [_undrawn(ds, n, getattr(module, "SWEPT", ())) for n in ds.data_vars]
    broken, drawn = sum(c[0] for c in counts), sum(c[1] for c in counts)
    if broken:
        text += (
            f" Of the drawn curves' {drawn + broken} computed points, {broken} are left out "
            "because the root there is not the mode the curve's label names (the curve is "
            "broken there)."
        )
    return text


def _failure_text(line: str) -> str:
    """One failed value in words: the swept value and its cause (the message's own advice
    where it names the 1/rev lag resonance)."""
    value, _, message = line.partition(":")
    if "1/rev" in message:
        return f"omega_h {value.strip()}, no periodic trim: the 1/rev lag resonance"
    if "exponents" in message:
        return f"omega_h {value.strip()}, an analysis with another count of roots"
    return f"omega_h {value.strip()}: {message.split(';')[0].strip()}"


def _undrawn(ds: xr.Dataset, name, swept) -> tuple[int, int]:
    """The broken and the drawn points of the curves of ``name`` (a ``_segment``
    companion) that draw any point, along the swept dimension (a value another sweep
    computed, segment -2, is neither)."""
    if not str(name).endswith("_segment") or str(name).removesuffix("_segment") not in ds:
        return 0, 0
    segment = ds[name]
    dims = [d for d in segment.dims if d in swept]
    if not dims or str(name).removesuffix("_segment").endswith("frequency"):
        return 0, 0  # a frequency curve shares its real part's points
    shown = (segment >= 0).any(dim=dims[0])
    broken = (segment == -1).where(shown, False)
    drawn = (segment >= 0).where(shown, False)
    return int(broken.sum()), int(drawn.sum())


def _definitions_markdown() -> list[str]:
    lines = ["## Definitions", ""]
    lines += [f"- **{term}**: {text}" for term, text in DEFINITIONS]
    return [*lines, ""]


def tally(claims) -> str:
    """The claims' verdicts counted: "53 claims: 42 reproduced, 8 partly, ...", the paper's
    rows and the model checks' apart."""
    paper = [
        c
        for c in claims
        if not c.figure.endswith("(model check)")
        and "model check" not in c.figure
        and not c.claim.startswith("(")
    ]
    checks = [c for c in claims if c not in paper]

    def count(rows) -> str:
        found = [(v, sum(c.verdict == v for c in rows)) for v in VERDICTS]
        return ", ".join(f"{n} {v}" for v, n in found if n)

    return (
        f"{len(claims)} claims. The paper's {len(paper)}: {count(paper)}. The model checks' "
        f"{len(checks)}: {count(checks)}."
    )


def _table_markdown(claims) -> list[str]:
    lines = [
        "| claim | figure | quantity | value | verdict | explanation | source |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in _claims_rows(claims):
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |")
    return [*lines, ""]


def _markdown(sections, claims, manifest) -> str:
    lines = ["# rotorbody comparison report", "", _INTRO, "", _blade_line(manifest), ""]
    lines += _definitions_markdown()
    if manifest["options"]["quick"]:
        lines += ["*Quick run: coarse sweeps, fewer cases.*", ""]
    lines += ["## Claims", "", tally(claims), "", "Each section below lists its own rows.", ""]
    for module, ds, png, section_claims in sections:
        lines += [
            f"## {module.TITLE}",
            "",
            section_text(module, ds),
            "",
            f"![{module.NAME}](figures/{png.name})",
            "",
        ]
        if section_claims:
            lines += _table_markdown(section_claims)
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

    def table(rows) -> str:
        cells = "".join(
            "<tr>"
            + "".join(
                f"<td class='{e(row[4]).replace(' ', '-')}'>{e(cell)}</td>"
                if i == 4
                else f"<td>{e(cell)}</td>"
                for i, cell in enumerate(row)
            )
            + "</tr>"
            for row in _claims_rows(rows)
        )
        return (
            "<table><tr><th>claim</th><th>figure</th><th>quantity</th><th>value</th>"
            f"<th>verdict</th><th>explanation</th><th>source</th></tr>{cells}</table>"
        )

    body = [
        "<h1>rotorbody comparison report</h1>",
        f"<p>{e(_INTRO)}</p>",
        f"<p>{e(_blade_line(manifest))}</p>",
        "<h2>Definitions</h2><ul>"
        + "".join(f"<li><b>{e(term)}</b>: {e(text)}</li>" for term, text in DEFINITIONS)
        + "</ul>",
        "<p><em>Quick run: coarse sweeps, fewer cases.</em></p>"
        if manifest["options"]["quick"]
        else "",
        f"<h2>Claims</h2><p>{e(tally(claims))} Each section below lists its own rows.</p>",
    ]
    for module, ds, png, section_claims in sections:
        data = base64.b64encode(png.read_bytes()).decode()
        text = section_text(module, ds)
        body.append(
            f"<h2>{e(module.TITLE)}</h2><p>{e(text)}</p>"
            f"<img alt='{e(module.NAME)}' src='data:image/png;base64,{data}'>"
            + (table(section_claims) if section_claims else "")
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
        ".partly{background:#ffd}.not-reproduced{background:#fdd}.not-checked{background:#eee}"
    )
    return (
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>rotorbody report</title>"
        f"<style>{style}</style></head><body>" + "".join(body) + "</body></html>"
    )
