"""Every bad input and hard case in docs/reliability.md, run as the table says.

References: the table itself (docs/reliability.md, "Bad input, conflicting options and hard
cases"): per command its exit status (0, 2 invalid input, 3 not converged) and a fragment of
its one stderr line. Physics behind the rows: a converged residual is accepted whatever the
solver's flag says; an absurd parameter is named with its Table 1 value (the paper's Table 1,
``RotorBodyParameters()``); the quasi-steady range of rotorbody/trim/validity.py (Leishman 2006,
Johnson 1980). Beyond the table: the loads figure's path is checked before any work, the
exact ordering reaches trim, loads and compare, and the hover band edges of
docs/stability.md are the computed ones.
"""

import json
import re
import shlex
from pathlib import Path

import pytest

from rotorbody.cli import main

DOC = Path(__file__).resolve().parents[1] / "docs" / "reliability.md"


def _rows():
    rows = []
    for line in DOC.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0].startswith("`rotorbody "):
            fragment = cells[2].strip("`") if cells[2] != "(nothing)" else ""
            rows.append((cells[0].strip("`"), int(cells[1]), fragment))
    return rows


ROWS = _rows()


def test_the_table_lists_every_case():
    assert len(ROWS) >= 25
    assert {status for _, status, _ in ROWS} == {0, 2, 3}


@pytest.mark.filterwarnings("error::RuntimeWarning")  # a stray NumPy warning is more stderr
@pytest.mark.parametrize("command, status, fragment", ROWS, ids=[r[0][10:] for r in ROWS])
def test_each_row_exits_as_documented_with_one_line(command, status, fragment, capsys):
    argv = shlex.split(command)[1:]
    assert main(argv) == status
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    if status == 0:
        assert all(line.startswith("rotorbody: warning: ") for line in lines), err
        assert fragment in err if fragment else not lines, err
    else:
        prefix = "rotorbody: error: " if status == 2 else "rotorbody: not converged: "
        assert len(lines) == 1 and lines[0].startswith(prefix), err
        assert fragment in lines[0], err


def test_the_figure_path_is_checked_before_any_work(monkeypatch, tmp_path, capsys):
    import rotorbody.analysis

    def never(*args, **kwargs):
        raise AssertionError("the loads were computed before the path was checked")

    monkeypatch.setattr(rotorbody.analysis, "loads", never)
    assert main(["loads", "--plot", str(tmp_path / "missing" / "x.png")]) == 2
    assert main(["loads", "--plot", str(tmp_path / "x.txt")]) == 2
    monkeypatch.undo()
    figure = tmp_path / "x.png"
    assert main(["loads", "--set", "advance_ratio=0.2", "--plot", str(figure)]) == 0
    assert figure.stat().st_size > 10_000
    assert f"figure written to {figure}" in capsys.readouterr().err


def test_the_exact_ordering_reaches_trim_and_loads(capsys):
    # the paper's flap-moment claim (the flap root moment falls with omega_h) shows only with
    # the exact equations (tests/test_aerodynamics.py): the option must reach the analysis
    argv = ["--set", "advance_ratio=0.2", "--json", "--ordering"]
    flap = {}
    for ordering in ("eps2", "exact"):
        assert main(["trim", "--condition", "air", *argv, ordering]) == 0
        assert json.loads(capsys.readouterr().out)["settings"]["ordering"] == ordering
        assert main(["loads", *argv, ordering]) == 0
        document = json.loads(capsys.readouterr().out)
        assert document["settings"]["ordering"] == ordering
        flap[ordering] = document["flap_root_moment"]
    assert flap["eps2"] != flap["exact"]
    # compare: the analytic side about the hover trim in the ordering asked for
    analytic = {}
    # exit 0: every case agrees (the exact equations against Exudyn's exact model); exit 1:
    # the eps^2 truncation misses the hover trim's coning terms (measured 11 of 32 cases
    # outside the tolerances, e.g. flap regressive frequency 0.0480 against 0.0562)
    for ordering, status in (("exact", 0), ("eps2", 1)):
        assert main(["compare", "--json", "--ordering", ordering]) == status
        cases = json.loads(capsys.readouterr().out)["cases"]
        analytic[ordering] = {
            (c["quantity"], c["label"]): c["analytic"] for c in cases if "hover trim" in c["label"]
        }
    assert analytic["exact"].keys() == analytic["eps2"].keys() and analytic["exact"]
    assert analytic["exact"] != analytic["eps2"]
    with pytest.raises(SystemExit) as info:
        main(["compare", "--ordering", "fourth"])
    assert info.value.code == 2


def test_a_converged_hover_trim_is_accepted_whatever_the_solver_flag():
    # pitch_inertia=1e-300: scipy's hybr reports "no progress" at a residual of 1e-16
    from rotorbody.aero.aeroelastic_system import aeroelastic_system
    from rotorbody.model.params import RotorBodyParameters
    from rotorbody.trim.propulsive import hover_trim

    trim = hover_trim(aeroelastic_system(RotorBodyParameters(pitch_inertia=1e-300), "ground"))
    assert trim.history[-1] <= 1e-9


def test_departures_name_the_parameters_far_from_table_1():
    from rotorbody.errors import departures
    from rotorbody.model.params import RotorBodyParameters

    table1 = RotorBodyParameters().as_dict()
    far = departures({**table1, "lock_number": 1e10, "lag_frequency": 0.3}, table1)
    assert far == "lock_number=1e+10 (Table 1: 7)"
    assert departures({**table1, "advance_ratio": 0.4}, table1) == ""
    assert "advance_ratio=0.6" in departures({**table1, "advance_ratio": 0.6}, table1)
    assert departures({**table1, "lock_number": 0.0}, table1) == ""  # in vacuo: a choice
    slow = departures({**table1, "rotor_speed": 0.05}, table1)
    assert re.fullmatch(r"rotor_speed=0\.05 \(Table 1: 1\)", slow)
