"""Errors: bad input raises BicycleError (a ValueError) with the command line's sentence; a panic is
a RuntimeError; the interpreter never crashes."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import bicycle_kane as bk

ROOT = Path(__file__).resolve().parents[3]


def cli():
    """The command line built by `cargo test` or `cargo build` in this repository, if there is one."""
    for profile in ["debug", "release"]:
        exe = ROOT / "target" / profile / "bicycle"
        if exe.exists():
            return exe
    return None


def cli_error(*args):
    """The sentence the command line prints after `error: ` for these arguments."""
    out = subprocess.run([str(cli()), *args], capture_output=True, text=True)
    assert out.returncode == 2, out
    assert out.stderr.startswith("error: ")
    return out.stderr[len("error: "):].strip()


# (Python call, the same on the command line)
CASES = [
    (lambda: bk.System("tricycle"), ["eval", "--model", "tricycle"]),
    (lambda: bk.System("whipple", "no/such/file.txt"), ["eval", "--params", "no/such/file.txt"]),
    (lambda: bk.System(set={"wheelbase": 1}), ["eval", "--set", "wheelbase=1"]),
    (lambda: bk.System("gyro", "benchmark"), ["eval", "--model", "gyro", "--params", "benchmark"]),
    (lambda: bk.System("whipple", "jason"), ["eig", "--params", "jason", "--speeds", "0:1:2"]),
    (lambda: bk.System().evaluate(q={"q99": 1}), ["eval", "--q", "q99=1"]),
    (lambda: bk.System(set={"rf": 50}).evaluate(), ["eval", "--set", "rf=50"]),
    (lambda: bk.System().linearize(float("nan")), ["linearize", "--speed", "nan"]),
    (lambda: bk.System().sweep("rr", [0, 0.5, 1], 5.0), ["sweep", "--speed", "5", "--vary", "rr=0:1:3"]),
    (lambda: bk.System().simulate(5.0, 0.0), ["simulate", "--speed", "5", "--t-end", "0"]),
    (lambda: bk.System().response("step", "T9", 5.0), ["response", "step", "--speed", "5", "--input", "T9"]),
    (lambda: bk.rider("nobody"), ["rider", "nobody"]),
    (lambda: bk.rider("jason", seat_on="tandem"), ["rider", "jason", "--seat-on", "tandem"]),
]


@pytest.mark.parametrize("call, args", CASES, ids=[" ".join(a) for _, a in CASES])
def test_bad_input_raises_the_command_lines_sentence(call, args):
    with pytest.raises(bk.BicycleError) as raised:
        call()
    message = str(raised.value)
    assert isinstance(raised.value, ValueError)
    assert "\n" not in message and "panicked" not in message
    if cli() is None:
        pytest.skip("the command line is not built (cargo build -p bicycle-cli)")
    assert message == cli_error(*args)


def test_messages_name_the_culprit():
    with pytest.raises(bk.BicycleError, match=r"^there is no model `tricycle` \(the models are: whipple, "):
        bk.System("tricycle")
    with pytest.raises(bk.BicycleError, match="no built-in parameter set, tyre or file named `nope`"):
        bk.parameter_set("nope")
    with pytest.raises(bk.BicycleError, match=r"^model `whipple` has no speed `u9`"):
        bk.System(nominal={"u9": 1.0})
    with pytest.raises(ValueError, match="`in a while` is not a response"):
        bk.System().response("in a while", "T7", 5.0)
    with pytest.raises(ValueError, match="has no state `q9`"):
        bk.System().eig(5.0, vectors=True, phase="q9")


def test_bad_arrays():
    b = bk.System()
    q, u = b.upright(5.0)
    with pytest.raises(bk.BicycleError, match=r"q must have 8 entries per state \(q1, q2, .*not shape \[7\]"):
        b.state_derivative(q[:7], u)
    with pytest.raises(bk.BicycleError, match="same number of states, not 2 and 3"):
        b.state_derivative(np.tile(q, (2, 1)), np.tile(u, (3, 1)))
    with pytest.raises(bk.BicycleError, match=r"both be one state \(1-D\) or both one state per row"):
        b.state_derivative(q, np.tile(u, (1, 1)))
    with pytest.raises(bk.BicycleError, match="r must give one row of inputs per state"):
        b.state_derivative(np.tile(q, (2, 1)), np.tile(u, (2, 1)), np.zeros((3, 3)))
    with pytest.raises(bk.BicycleError, match="speeds must be a number or a 1-D array"):
        b.eig(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="could not convert string to float"):  # numpy's message
        b.state_derivative("upright", u)
    with pytest.raises(TypeError, match="params must be"):
        bk.System("whipple", 42)


def test_unsolvable_states_name_the_row():
    b = bk.System()
    q, u = b.upright(5.0)
    qs, us = np.tile(q, (100, 1)), np.tile(u, (100, 1))
    qs[41, 3] = np.nan
    with pytest.raises(bk.BicycleError, match=r"^state 41: non-finite"):
        b.state_derivative(qs, us)
    # The system is still usable afterwards.
    assert b.state_derivative(q, u).shape == (16,)


def test_a_panic_is_a_runtime_error_not_a_crash():
    with pytest.raises(RuntimeError, match=r"internal error in bicycle_kane \(a bug, please report it\): the panic the tests ask for"):
        bk._native._internal_error_for_tests()
    assert bk.System().critical_speeds()["weave"] > 4
