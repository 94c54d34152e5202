"""Bicycle-rider equations of motion in Moore's (2012) formulation, computed in Rust.

The models (``models()``: the Whipple bicycle and its extensions: lateral force, GyroBike flywheel,
leaning rider, rider arms, flexible rider, and combinations such as ``gyro+lean``) are derived with
Kane's method and generated as Rust; this package evaluates, linearises, analyses and simulates
them with numpy arrays in and out, as the ``bicycle`` command line does.

>>> import bicycle_kane as bk
>>> bike = bk.System("whipple", "benchmark")
>>> speeds = bike.critical_speeds()
>>> round(speeds["weave"], 6), round(speeds["capsize"], 6)
(4.292383, 6.024262)

Parameter sets (``params``) are built-in names (``parameter_sets()``), bicycles (``bicycles()``),
files (Moore TOML, BicycleParameters benchmark or raw measurement files), ``BICYCLE+RIDER``
(``rigid+jason``, ``FisherMeasured.txt+chris``; riders: ``riders()``), dicts in Moore form or in
BicycleParameters' benchmark form, or lists of these. A bicycle computed from raw measurements keeps
their uncertainties (``parameter_std``).
Studies of many sets (``study``: grids, samples, lists of sets) run on Dask, on this machine's
cores or a cluster's.
Bad input raises ``BicycleError`` (a ``ValueError``) with the command line's one-sentence message.
Long computations release the GIL, so other Python threads keep running.
"""

from ._native import (
    BicycleError,
    System,
    __version__,
    bicycles,
    model_info,
    models,
    parameter_set,
    parameter_sets,
    parameter_std,
    rider,
    riders,
)
from .study import study

__all__ = [
    "BicycleError",
    "System",
    "__version__",
    "bicycles",
    "model_info",
    "models",
    "parameter_set",
    "parameter_sets",
    "parameter_std",
    "rider",
    "riders",
    "study",
]
