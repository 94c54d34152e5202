"""Bicycles from raw measurements and riders seated on them, as the command line takes them."""

import math
from pathlib import Path

import pytest

import bicycle_kane as bk

DATA = Path(__file__).resolve().parents[2] / "bicycle" / "data"


def test_builtin_bicycles_and_riders_are_bicycleparameters():
    assert "fisher" in bk.bicycles() and len(bk.bicycles()) == 13
    assert bk.riders() == ["aurelia", "charlie", "child", "chris", "jason", "luke", "mont"]


def test_a_raw_measurement_file_with_a_rider_is_a_system():
    raw = str(DATA / "bicycles" / "FisherMeasured.txt")
    with pytest.warns(UserWarning, match="`Fisher` has no seating measurements"):
        system = bk.System("whipple", f"{raw}+chris")
    eigenvalues = system.eig([0.0, 5.0])
    assert eigenvalues.shape == (2, 4)
    # The raw file and the built-in bicycle are the same numbers.
    assert bk.parameter_set(raw) == bk.parameter_set("fisher")


def test_measured_values_carry_their_uncertainties():
    std = bk.parameter_std("browser")
    # BicycleParameters 1.5.2: rR = 0.340958858855+/-0.000122426879301 (BrowserBenchmark.txt).
    assert math.isclose(std["rr"], 0.000122426879301, rel_tol=1e-9)
    assert bk.parameter_std("benchmark") == {}
    # A seated rider adds none: the front frame keeps the bicycle's deviations, and the rear frame,
    # the exact rider lumped into it, the bicycle frame's (its mass's deviation is the frame's).
    seated, alone = bk.parameter_std("browser+jason"), bk.parameter_std("browser")
    assert seated["rf"] == alone["rf"]
    assert math.isclose(seated["mc"], alone["mc"], rel_tol=1e-12)
    assert seated["ic11"] > 0


def test_a_rider_file_seats_on_a_bicycle_file():
    raw = str(DATA / "bicycles" / "CrescendoMeasured.txt")
    meas = str(DATA / "riders" / "JasonYeadonMeas.txt")
    seated = bk.rider(meas, seat_on=raw)
    assert math.isclose(seated["rider"]["mB"], 83.5)
    # No configuration file: the default hunch bends the elbows 20 degrees.
    assert math.isclose(-seated["configuration"]["A1A2extension"], math.pi / 9, rel_tol=1e-9)


def test_bicycleparameters_arithmetic_is_named():
    ours = bk.parameter_set("rigid+jason")
    theirs = bk.parameter_set("rigid+jason@bicycleparameters")
    assert ours["rf"] == theirs["rf"] and ours["ic11"] != theirs["ic11"]


def test_a_bad_bicycle_file_is_one_sentence(tmp_path):
    bike = tmp_path / "bike.toml"
    bike.write_text("[measured]\nlst = 0.5\n")
    with pytest.raises(bk.BicycleError, match="gives the seating measurement `lst` but not `lsp`"):
        bk.System("whipple", f"{bike}+chris")
