"""Type stubs of the extension module bicycle_kane._native (re-exported by bicycle_kane)."""

import os
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, TypedDict, Union, final, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "BicycleError",
    "__version__",
    "models",
    "model_info",
    "parameter_sets",
    "parameter_set",
    "rider",
    "_internal_error_for_tests",
    "System",
]

__version__: str

_Number = Union[float, int, np.floating, Any]
"""A number: float, int, numpy scalar or an ``uncertainties`` number (its nominal value)."""

_ParameterPart = Union[str, "os.PathLike[str]", Mapping[str, _Number], Any]
"""A set's name or file, a dict (Moore or benchmark form), or a BicycleParameters object."""

_Params = Union[_ParameterPart, Sequence[_ParameterPart]]
"""A parameter set, or parts of one combined in order (a later part wins)."""

_Assignments = Union[Mapping[str, _Number], str]
"""Values by name: ``{"k9": 128}`` or the command line's ``"k9=128,c9=50"``."""

class BicycleError(ValueError):
    """Bad input or a state the model cannot be solved at, in the one sentence the command line prints."""

class _Variable(TypedDict):
    name: str
    doc: str
    unit: str
    component: str
    local: str

class _Parameter(_Variable):
    key: str

class _ModelInfo(TypedDict):
    name: str
    doc: str
    components: list[str]
    coordinates: list[_Variable]
    speeds: list[_Variable]
    inputs: list[_Variable]
    parameters: list[_Parameter]
    outputs: list[_Variable]
    dependent_coordinates: list[str]
    dependent_speeds: list[str]
    reduced_states: list[str]
    reduced_inputs: list[str]
    operation_counts: dict[str, int]

class _BodyPose(TypedDict):
    name: str
    component: str
    mass: float
    position: NDArray[np.float64]
    inertia: NDArray[np.float64]

class _Speeds(TypedDict):
    weave: Optional[float]
    capsize: Optional[float]
    bifurcation: Optional[float]

class _MonteCarloSpeeds(TypedDict):
    samples: int
    seed: int
    failed: int
    mean: _Speeds
    std: _Speeds
    count: _Speeds

class _CriticalSpeeds(TypedDict, total=False):
    weave: Optional[float]
    capsize: Optional[float]
    bifurcation: Optional[float]
    std: _Speeds
    monte_carlo: _MonteCarloSpeeds

class _Sensitivity(TypedDict):
    name: str
    value: float
    unit: str
    derivative: dict[str, float]
    elasticity: dict[str, Optional[float]]

class _Evaluation(TypedDict):
    q: dict[str, float]
    u: dict[str, float]
    udot: dict[str, float]
    residual: float

class _Simulation(TypedDict):
    t: NDArray[np.float64]
    q: dict[str, NDArray[np.float64]]
    u: dict[str, NDArray[np.float64]]
    energy: NDArray[np.float64]
    residual: NDArray[np.float64]
    fell: Optional[float]
    lateral: list[str]

def models() -> list[str]:
    """The names of the models in the catalogue, in order (``whipple``, ``lateral``, ``gyro``, ...)."""

def model_info(name: str) -> _ModelInfo:
    """A description of model ``name``, as ``bicycle models --format json`` gives it."""

def parameter_sets() -> list[str]:
    """The names of the built-in parameter sets (``benchmark``, ``rigid-jason``, ``gyrobike``, ...)."""

def parameter_set(params: _Params, model: Optional[str] = None) -> dict[str, float]:
    """A parameter set in Moore form as a dict, as ``bicycle params SET`` shows it."""

def parameter_std(params: _Params) -> dict[str, float]:
    """The standard deviations of a parameter set's values that carry one (measured bicycles)."""

def bicycles() -> list[str]:
    """The names of the built-in bicycles (BicycleParameters' measured bicycles)."""

def riders() -> list[str]:
    """The names of the built-in riders (BicycleParameters' Yeadon measurements)."""

def rider(
    name_or_file: str,
    cfg: Optional[str] = None,
    seat_on: Optional[str] = None,
    densities: Literal["dempster", "chandler", "clauser"] = "dempster",
) -> dict[str, Any]:
    """A rider's body from Yeadon's inertia model, alone or seated on a bicycle (``bicycle rider``)."""

def _internal_error_for_tests() -> None:
    """Panics in Rust, to check that a panic reaches Python as ``RuntimeError``."""

@final
class System:
    """A model of the catalogue with its parameter values: the object every analysis starts from.

    ``params`` defaults to the set the model is analysed with (``benchmark`` for ``whipple``; a
    model with tyres adds the Schwalbe tyre at 400 kPa)."""

    def __new__(
        cls,
        model: str = "whipple",
        params: Optional[_Params] = None,
        set: Optional[_Assignments] = None,
        nominal: Optional[_Assignments] = None,
    ) -> "System": ...
    @property
    def model(self) -> str:
        """The model's catalogue name."""
    @property
    def info(self) -> _ModelInfo:
        """The model's description (see ``model_info``)."""
    @property
    def parameters(self) -> dict[str, float]:
        """The parameter values by the model's names, in its order (SI units)."""
    @property
    def set_name(self) -> str:
        """The parameter set's name."""
    @property
    def source(self) -> str:
        """Where the parameter set's numbers come from."""
    @property
    def nominal(self) -> dict[str, float]:
        """The nominal speeds of the operating point besides the forward speed."""
    @property
    def coordinates(self) -> list[str]:
        """The names of the coordinates, in the order of ``q``."""
    @property
    def speeds(self) -> list[str]:
        """The names of the speeds, in the order of ``u``."""
    @property
    def inputs(self) -> list[str]:
        """The names of the inputs, in the order of ``r``."""
    @property
    def states(self) -> list[str]:
        """The states of the reduced linear model (coordinates, then their speeds)."""
    def upright(self, speed: float) -> Tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The upright, straight-ahead steady motion at ``speed`` [m/s]: ``(q, u)``, dependents solved."""
    def solve(self, q: ArrayLike, u: ArrayLike) -> Tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Solves the dependent coordinates and speeds of one state or one state per row."""
    def state_derivative(
        self, q: ArrayLike, u: ArrayLike, r: Optional[ArrayLike] = None
    ) -> NDArray[np.float64]:
        """``[q', u']`` at one state (1-D) or one state per row (2-D), dependents solved first."""
    def evaluate(
        self,
        q: Optional[_Assignments] = None,
        u: Optional[_Assignments] = None,
        r: Optional[_Assignments] = None,
    ) -> _Evaluation:
        """The state derivative at a state given by name, as ``bicycle eval`` prints it."""
    def linearize(
        self, speed: float, full: bool = False
    ) -> Tuple[NDArray[np.float64], NDArray[np.float64], list[str], list[str]]:
        """``(A, B, states, inputs)`` of the linear model about the upright motion at ``speed``."""
    def canonical(
        self,
    ) -> Tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """The benchmark canonical matrices ``(M, C1, K0, K2)`` over the reduced coordinates."""
    @overload
    def eig(
        self, speeds: Union[float, ArrayLike], vectors: Literal[False] = False, phase: None = None
    ) -> NDArray[np.complex128]: ...
    @overload
    def eig(
        self, speeds: Union[float, ArrayLike], vectors: Literal[True], phase: Optional[str] = None
    ) -> Tuple[NDArray[np.complex128], NDArray[np.complex128]]: ...
    @overload
    def sweep(
        self,
        name: str,
        values: Union[float, ArrayLike],
        speed: float,
        vectors: Literal[False] = False,
        phase: None = None,
    ) -> NDArray[np.complex128]: ...
    @overload
    def sweep(
        self,
        name: str,
        values: Union[float, ArrayLike],
        speed: float,
        vectors: Literal[True],
        phase: Optional[str] = None,
    ) -> Tuple[NDArray[np.complex128], NDArray[np.complex128]]: ...
    def critical_speeds(
        self, max_speed: float = 10.0, samples: Optional[int] = None, seed: int = 1
    ) -> _CriticalSpeeds:
        """Weave, capsize and bifurcation speeds [m/s] on ``[0, max_speed]``, ``None`` where none;
        ``std`` where the parameters carry uncertainties, ``monte_carlo`` with ``samples``."""
    def body_poses(self) -> list[_BodyPose]:
        """Every body at the nominal upright configuration in the benchmark frame (x forward, y
        right, z down from the rear contact): mass [kg], mass centre [m], central inertia [kg m^2]."""
    def sensitivity(
        self, speed: Optional[float] = None, max_speed: float = 10.0, benchmark: bool = False
    ) -> list[_Sensitivity]:
        """Each free parameter's derivatives and elasticities of the critical speeds (or of the
        eigenvalues at ``speed``), most influential first."""
    def control(
        self,
        speed: float,
        input: Literal["steer", "roll"] = "steer",
        rule: Literal["published", "pole-placement"] = "published",
        gains: Optional[Mapping[str, float]] = None,
        frequencies: Optional[ArrayLike] = None,
    ) -> dict[str, Any]:
        """The bicycle with a rider in the loop (Hess, Moore and Hubbard's manual control model):
        gains, crossovers, closed-loop eigenvalues, the handling quality metric and the loops'
        transfer functions (complex arrays at ``frequencies``); ``"failure"`` says why where the
        rules give no stable controller (the numbers are then ``None``)."""
    def lane_change(
        self,
        speed: float,
        lane: Literal["double", "single"] = "double",
        input: Literal["steer", "roll"] = "steer",
        rule: Literal["published", "pole-placement"] = "published",
        gains: Optional[Mapping[str, float]] = None,
    ) -> dict[str, Any]:
        """HumanControl's lane change tracked by the controlled bicycle: arrays against time."""
    def response(
        self,
        kind: Literal["impulse", "step", "frequency"],
        input: str,
        speed: float,
        t_end: float = 5.0,
        outputs: int = 501,
        frequencies: Optional[ArrayLike] = None,
    ) -> dict[str, Any]:
        """Impulse, step or frequency response of the reduced linear model to one input."""
    def simulate(
        self,
        speed: float,
        t_end: float,
        init: Optional[_Assignments] = None,
        outputs: int = 101,
        fall_angle: float = 1.0471975511965976,
        rtol: float = 1e-10,
        atol: float = 1e-12,
        pulses: Optional[Sequence[str]] = None,
        linear_tyres: bool = False,
    ) -> _Simulation:
        """Nonlinear simulation from the upright motion at ``speed``, stopping if the bicycle falls;
        ``pulses`` hold inputs over intervals (``"Fyr=50:0.5:0.6"``, the kick plate's push), and on
        tyres named in the parameters each tyre's full law applies unless ``linear_tyres``."""

def study_spec(
    model: str,
    params: str,
    set: Optional[Mapping[str, float]],
    vary: list[str],
    samples: Optional[int],
    seed: int,
    sample: list[str],
    sets: Optional[str],
    results: str,
    max_speed: float,
) -> str:
    """A study's spec as JSON, from ``bicycle study``'s options."""
def study_shape(spec: str) -> tuple[int, list[str]]:
    """The study's number of rows and its columns."""
def study_rows(spec: str, start: int, stop: int, parallel: bool = True) -> dict[str, Any]:
    """Rows ``start..stop`` of the study as columns by name (numpy arrays; lists of ``str`` for
    ``set`` and ``error``)."""
