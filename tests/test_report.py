"""The comparison report (``rotorbody report``): files, claims, cache.

References: the paper's figures and claims (each row of claims.json names its figure); the
report's own contract (issue: every figure, the claims table with a computed value per row,
NetCDF data with the parameters as attributes, a manifest, a cached re-run).
"""

import json
import os
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from rotorbody.cli import main
from rotorbody.report.audit import audit, curves
from rotorbody.report.build import DEFINITIONS
from rotorbody.report.claims import VERDICTS, Claim, Part, grade
from rotorbody.report.figures import registry
from rotorbody.report.figures._sweep import runs


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    assert main(["report", "--quick", "--out", str(out)]) == 0
    return out


def test_quick_report_writes_every_figure_and_the_claims(report):
    names = list(registry())
    for name in names:
        assert (report / "figures" / f"{name}.png").stat().st_size > 10_000
        ds = xr.load_dataset(report / "data" / f"{name}.nc", engine="scipy")
        assert json.loads(ds.attrs["parameters"])["n_blades"] >= 2
    claims = json.loads((report / "claims.json").read_text())
    assert len(claims) >= 8
    keys = {"claim", "figure", "quantity", "value", "verdict", "explanation", "source", "parts"}
    for row in claims:
        assert set(row) == keys
        assert row["value"].strip() and row["verdict"] in VERDICTS
        if row["verdict"] != "reproduced":
            assert row["explanation"].strip(), row["claim"]
    page = (report / "report.html").read_text()
    assert page.count("data:image/png;base64,") == len(names)
    assert "Claims" in page and (report / "report.md").read_text().count("![") == len(names)
    manifest = json.loads((report / "manifest.json").read_text())
    assert set(manifest["figures"]) == set(names)
    mask = os.umask(0)
    os.umask(mask)
    for written in (report / "claims.json", report / "data" / "fig13.nc", report / "report.html"):
        assert written.stat().st_mode & 0o777 == 0o666 & ~mask, written  # the user's umask
    assert manifest["packages"]["exudyn"] != "not installed" and manifest["git_commit"]


def test_every_variable_and_coordinate_describes_itself(report):
    # CF conventions: long_name and units on every name of every dataset (issue 16)
    for name in registry():
        ds = xr.load_dataset(report / "data" / f"{name}.nc", engine="scipy")
        for key in (*ds.data_vars, *ds.coords):
            attrs = ds[key].attrs
            assert attrs.get("long_name") and attrs.get("units"), (name, key)


def test_claim_verdicts_are_pinned(report):
    # scikit-fem pins its examples' numbers; we pin every claim row's verdict (the file says
    # why): a claim flipping from reproduced, or a row lost, fails here
    pinned = json.loads((Path(__file__).parent / "data" / "quick_report_verdicts.json").read_text())
    expected = {(r["figure"], r["claim"]): r["verdict"] for r in pinned["verdicts"]}
    rows = json.loads((report / "claims.json").read_text())
    got = {(r["figure"], r["claim"]): r["verdict"] for r in rows}
    assert set(got) == set(expected), set(got) ^ set(expected)
    changed = {k: (expected[k], v) for k, v in got.items() if v != expected[k]}
    assert not changed, changed


def test_every_verdict_is_its_parts_graded_by_the_written_rules(report):
    # docs/report.md "Verdicts": reproduced (every part holds), partly (some do, some do
    # not), not reproduced (none holds), not checked (a part lacks its values)
    rows = json.loads((report / "claims.json").read_text())
    for row in rows:
        parts = [Part(**p) for p in row["parts"]]
        assert parts and all(p.test.strip() and p.statement.strip() for p in parts), row["claim"]
        assert row["verdict"] == grade(parts), row["claim"]
    rules = (Path(__file__).parents[1] / "docs" / "report.md").read_text()
    for verdict in VERDICTS:  # each verdict's rule is written where a reader looks
        assert f"**{verdict}**" in rules, verdict
    # the paper's checkable statements that had no row (issue 28) have one now
    claims = {row["claim"] for row in rows}
    for words in MISSING_ROWS:
        assert any(words in claim for claim in claims), words


MISSING_ROWS = (
    "for low omega_h, the lag root moments are very close to that of the baseline",
    "with an increase of higher harmonic root moments",
    "The lag regressive mode frequency in the rotating system is below 1/rev",
    "The pitch mode once again shows an increase and decrease in damping",
    "the damping of the system is increased in the region of omega_h > 0.38",
    "The dip in the lag progressive mode damping can be traced to the coupling",
    "are similar except for the locations of the dips",
    "The omega_h beyond which the lag regressive mode is stable depends on omega_r",
)


def test_every_drawn_root_is_the_mode_its_label_names(report):
    # the root audit (rotorbody/report/audit.py) over every curve of the quick report
    audited = 0
    for name in registry():
        ds = xr.load_dataset(report / "data" / f"{name}.nc", engine="scipy")
        assert audit(ds) == [], name
        if name in ("fig5-7", "fig10-12", "fig13", "fig14"):  # the mode curves' figures
            drawn = sum(int(np.isfinite(ds[c].values).sum()) for c in curves(ds))
            assert drawn > 10, name
            audited += drawn
    assert audited > 1000


def test_the_audit_catches_a_swapped_label(report):
    ds = xr.load_dataset(report / "data" / "fig10-12.nc", engine="scipy")
    labels = list(ds.mode.values)
    i, j = labels.index("lag regressive"), labels.index("lag progressive")
    labels[i], labels[j] = labels[j], labels[i]
    swapped = ds.assign_coords(mode=labels)  # the curves drawn under each other's name
    problems = audit(swapped)
    assert any("[lag regressive]" in p for p in problems)
    assert any("[lag progressive]" in p for p in problems)


def test_the_report_is_self_contained(report):
    text = (report / "report.md").read_text()
    assert "## Definitions" in text
    for term, _ in DEFINITIONS:  # normalisation, per rev, Re s and damping, signs, ...
        assert f"**{term}**" in text
    # every file the report names is in its folder (no docs/conventions.md, no docs/...)
    named = set(re.findall(r"[\w./-]+\.(?:md|py|nc|png|json|html|toml|txt)\b", text))
    missing = [n for n in named if not (report / n).exists()]
    assert not missing, missing
    for phrase in ("CONVENTIONS", "the issue", "docs/", "True", "1 points"):
        assert phrase not in text, phrase
    # every section has its words: two to four sentences beyond the title
    for section in text.split("\n## ")[2:]:
        if section.startswith(("Claims", "Definitions", "Manifest")):
            continue
        words = section.split("\n\n")[1]
        assert words.count(". ") + 1 >= 2, section[:80]


def test_rerun_uses_the_cache(report, capsys):
    assert main(["report", "--quick", "--out", str(report), "--only", "fig13"]) == 0
    manifest = json.loads((report / "manifest.json").read_text())
    assert manifest["figures"]["fig13"]["cached"] is True
    assert "cached" in capsys.readouterr().err


def test_bad_figure_name_and_verdict():
    assert main(["report", "--only", "fig99", "--out", "/tmp/rotorbody-never"]) == 2
    with pytest.raises(ValueError, match="verdict"):
        Claim("c", "f", "q", "v", "maybe")


def test_the_verdict_rules():
    yes, no, unknown = Part("a", True, "t"), Part("b", False, "t"), Part("c", None, "t")
    assert grade([yes, yes]) == "reproduced"
    assert grade([yes, no]) == "partly"
    assert grade([no, no]) == "not reproduced"
    assert grade([yes, unknown]) == "not checked"
    with pytest.raises(ValueError, match="grade"):  # a verdict its parts do not give
        Claim("c", "f", "q", "v", "reproduced", parts=(yes, no))
    graded = Claim.graded("c", "f", "q", "v", [yes, no], explanation="why")
    assert graded.verdict == "partly" and graded.explanation.startswith("why; b: does not hold")


def test_each_figure_names_the_paper_figure_and_labels_its_axes(report):
    # The report as a reader sees it: every figure's title carries the paper's figure number
    # (or says it is the cross-model check, a published case, or beyond the paper), every
    # panel with data has axis labels.
    import matplotlib

    matplotlib.use("Agg")
    for name, module in registry().items():
        ds = xr.load_dataset(report / "data" / f"{name}.nc", engine="scipy")
        fig = module.plot(ds)
        title = fig._suptitle.get_text() if fig._suptitle else ""
        sources = ("Fig", "model", "Hammond", "Beyond the paper")
        assert any(source in title for source in sources), name
        for ax in fig.axes:
            if ax.has_data():
                assert ax.get_xlabel() and ax.get_ylabel(), (name, ax.get_title())


def test_parallel_map_keeps_order_and_checks_the_worker_count(monkeypatch):
    import operator

    from rotorbody.report.figures._parallel import parallel_map

    pairs = [(k, 10 * k) for k in range(5)]
    monkeypatch.setenv("ROTORBODY_WORKERS", "2")
    assert parallel_map(operator.add, pairs) == [11 * k for k in range(5)]
    monkeypatch.setenv("ROTORBODY_WORKERS", "0")
    with pytest.raises(ValueError, match="ROTORBODY_WORKERS"):
        parallel_map(operator.add, pairs)


def test_progress_reports_every_tenth_off_a_terminal_and_redraws_on_one():
    import io

    from rotorbody.report.figures._parallel import Progress

    log = io.StringIO()  # not a terminal: one line per further tenth
    progress = Progress(20, "sweep", log)
    for _ in range(20):
        progress.step()
    lines = log.getvalue().splitlines()
    assert len(lines) == 10 and lines[-1].startswith("  sweep [") and "20/20 points" in lines[-1]

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    screen = Terminal()
    progress = Progress(3, "sweep", screen)
    for _ in range(3):
        progress.step()
    drawn = screen.getvalue()  # redrawn in place, one newline at the end
    assert drawn.startswith("\r") and drawn.endswith("\n") and drawn.count("\n") == 1
    assert "3/3 points" in drawn.rsplit("\r", 1)[-1]


def test_report_with_another_blade_model(tmp_path):
    # --set blade_model=NAME runs the figures with that analytic blade model; the figures
    # that need the multibody model (rigid blade only) are skipped and the page says so.
    out = tmp_path / "elastic"
    code = main(
        [
            "report",
            "--quick",
            "--only",
            "fig5-7,cross-models",  # one cheap figure (about the hover trim)
            "--out",
            str(out),
            "--set",
            "blade_model=elastic-hinged",
        ]
    )
    assert code == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["options"]["blade_model"] == "elastic-hinged"
    assert manifest["figures"]["cross-models"] == {
        "title": manifest["figures"]["cross-models"]["title"],
        "skipped": "rigid blade only",
    }
    data = xr.load_dataset(out / "data" / "fig5-7.nc")
    assert json.loads(data.attrs["parameters"])["blade_model"] == "elastic-hinged"
    assert "Blade model: elastic-hinged" in (out / "report.md").read_text()
    bad = ["report", "--quick", "--out", str(out), "--set"]
    assert main([*bad, "lock_number=3"]) == 2
    assert main([*bad, "blade_model=wooden"]) == 2


@pytest.mark.slow
@pytest.mark.parametrize(
    "model, only",
    [("elastic-hinged", None), ("elastic-4", "fig14")],
)
def test_paper_figures_with_the_elastic_blades(tmp_path, model, only):
    # Every paper figure with the hinged elastic blade (the multibody sections skipped), and
    # a figure with the clamped hingeless blade, which needs 4 assumed modes to reach the
    # paper's soft rotor (flap 1.05 and lag 0.35 per rev are below the 2-mode blade's
    # zero-stiffness frequencies, 1.0726 and 0.388: `elastic` is refused, naming elastic-4).
    # Every claim row's verdict is pinned, as the rigid blade's are
    # (tests/data/quick_report_verdicts_elastic.json says how to regenerate it).
    out = tmp_path / model
    args = ["report", "--quick", "--out", str(out), "--set", f"blade_model={model}"]
    assert main(args + (["--only", only] if only else [])) == 0
    manifest = json.loads((out / "manifest.json").read_text())
    names = [only] if only else list(registry())
    for name in names:
        entry = manifest["figures"][name]
        if "skipped" in entry:
            assert entry["skipped"] == "rigid blade only"
            continue
        data = xr.load_dataset(out / "data" / f"{name}.nc", engine="scipy")
        if name.startswith("fig"):  # a paper figure's rotor
            assert json.loads(data.attrs["parameters"])["blade_model"] == model
    rows = json.loads((out / "claims.json").read_text())
    assert rows and all(row["verdict"] in VERDICTS for row in rows)
    path = Path(__file__).parent / "data" / "quick_report_verdicts_elastic.json"
    pinned = json.loads(path.read_text())["verdicts"][model]
    expected = {(r["figure"], r["claim"]): r["verdict"] for r in pinned}
    got = {(r["figure"], r["claim"]): r["verdict"] for r in rows}
    assert set(got) == set(expected), set(got) ^ set(expected)
    changed = {k: (expected[k], v) for k, v in got.items() if v != expected[k]}
    assert not changed, changed


def _curves(ds: xr.Dataset, dim: str):
    """Every drawn run of every 1-D numeric curve of a dataset along ``dim``, with a name
    saying where it is: a curve's points split where it is broken (NaN, or another tracked
    branch: its ``_segment`` companion) and passed over where its sweep has no value (segment
    -2); all-NaN curves (a mode one case lacks) left out."""
    for name, variable in ds.data_vars.items():
        if dim not in variable.dims or variable.dtype.kind not in "fc":
            continue
        if str(name).endswith(("_content", "_segment")):
            continue
        others = [d for d in variable.dims if d != dim]
        stacked = variable.transpose(*others, dim).values.reshape(-1, ds.sizes[dim])
        segment = ds.get(f"{name}_segment")
        segments = (
            segment.transpose(*others, dim).values.reshape(-1, ds.sizes[dim])
            if segment is not None
            else np.zeros(stacked.shape, int)
        )
        index = [()] if not others else list(np.ndindex(*[ds.sizes[d] for d in others]))
        for where, curve, branch in zip(index, stacked, segments, strict=True):
            own = branch != -2
            x, y, branch = ds[dim].values[own], curve[own], branch[own]
            selection = {d: ds[d].values[i] for d, i in zip(others, where, strict=True)}
            for run in runs(y, branch):
                yield f"{name} {selection} run {x[run][0]:.4g}", x[run], y[run]


def _stand_out(x, y, multiple=2.5):
    """Points off the line through their neighbours by more than ``multiple`` times the
    neighbours' own largest change (any of y[i+1]-y[i-1], y[i-1]-y[i-2], y[i+2]-y[i+1]) plus
    1 % of the curve's range: the issue's one-point spike, written out point by point."""
    out, span = [], float(np.ptp(y))
    for i in range(1, len(y) - 1):
        t = (x[i] - x[i - 1]) / (x[i + 1] - x[i - 1])
        off = abs(y[i] - (y[i - 1] + t * (y[i + 1] - y[i - 1])))
        changes = [abs(y[i + 1] - y[i - 1])]
        changes += [abs(y[i - 1] - y[i - 2])] if i >= 2 else []
        changes += [abs(y[i + 2] - y[i + 1])] if i + 2 < len(y) else []
        if off > multiple * max(changes) + 0.01 * span + 1e-6:
            out.append(round(float(x[i]), 4))
    return out


def test_no_tracked_curve_has_a_one_point_spike(report):
    # issue 16: a branch jump, or a feature narrower than the grid (the lag regressive mode
    # meeting the free body's roll root near omega_h = 1.09 in flight), shows as one point
    # off its neighbours; the tracked sweeps are resolved until none is (Kato: the eigenvalues
    # are continuous in the parameter, so a resolved branch has none)
    checked, spiky = 0, {}
    for name, module in registry().items():
        ds = xr.load_dataset(report / "data" / f"{name}.nc", engine="scipy")
        for dim in getattr(module, "SWEPT", ()):
            for where, x, y in _curves(ds, dim):
                assert np.isfinite(y).all(), (name, where)
                if y.size < 3:
                    continue
                checked += 1
                if _stand_out(x, y):
                    spiky[(name, where)] = _stand_out(x, y)
    assert checked >= 50 and not spiky, spiky


def test_the_spike_check_finds_a_spike():
    # the check above can fail: a smooth curve passes, the same with one point moved does not
    x = np.linspace(0.0, 2.0, 21)
    y = np.sin(2.0 * x)
    assert not _stand_out(x, y) and not _stand_out(x, np.abs(x - 1.0))  # a corner passes
    y[7] += 0.3
    assert _stand_out(x, y) == [round(float(x[7]), 4)]


def test_claims_stand_when_any_one_grid_point_is_dropped(report):
    # issue 16: a verdict read off one grid point is not a finding; drop each point of each
    # swept coordinate in turn and every claim's verdict stays
    for name, module in registry().items():
        ds = xr.load_dataset(report / "data" / f"{name}.nc", engine="scipy")
        expected = [c.verdict for c in module.claims(ds)]
        for dim in (*getattr(module, "SWEPT", ()), *getattr(module, "GRIDS", ())):
            for i in range(ds.sizes[dim]):
                got = [c.verdict for c in module.claims(ds.drop_isel({dim: i}))]
                assert got == expected, (name, dim, float(ds[dim][i]))


def test_every_claim_says_where_its_value_comes_from(report):
    # issue 16: claims.json names, per claim, the data file and the dataset's variables (or
    # attributes) its value is computed from, so a reader can derive it again
    names = {module.NAME for module in registry().values()}
    for row in json.loads((report / "claims.json").read_text()):
        prefix, _, rest = row["source"].partition(": ")
        name = prefix.removeprefix("data/").removesuffix(".nc")
        assert name in names and rest.strip(), row
        ds = xr.load_dataset(report / prefix, engine="scipy")
        known = {*ds.data_vars, *ds.coords, *ds.attrs}
        words = {w.strip(",;:()[]") for w in rest.replace("=", " ").split()}
        stems = {w.rstrip("*") for w in words if w.endswith("*")}
        assert words & known or any(k.startswith(tuple(stems)) for k in known), row


def test_the_cache_key_follows_the_code_the_numbers_depend_on(tmp_path):
    # a change to rotorbody/ (the tracker, a trim) invalidates the cached figures as a change to
    # the figure module does: the key hashes those sources
    from rotorbody.model.params import RotorBodyParameters
    from rotorbody.provenance import CODE_ROOTS, code_version
    from rotorbody.report import build
    from rotorbody.report.figures import fig13

    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "b.py").write_text("y = 1\n")
    before = code_version((tmp_path,))
    single = code_version((tmp_path / "b.py",))  # a root may be one file (loads.py)
    (tmp_path / "a.py").write_text("x = 2\n")
    assert code_version((tmp_path,)) != before
    assert code_version((tmp_path / "b.py",)) == single
    # the default roots are the computing rooms, every one of them present
    package = Path(build.__file__).resolve().parents[1]
    assert all((package / root).exists() for root in CODE_ROOTS)
    assert {"model", "aero", "trim", "stability", "loads.py", "multibody"} <= set(CODE_ROOTS)
    base = RotorBodyParameters()
    keys = [build._cache_key(fig13, base, True, "model", code) for code in ("one", "two")]
    assert keys[0] != keys[1]
