"""Type stubs of the Rust extension (crates/gravpy). Checked by mypy.stubtest in CI."""

from typing import Any, Callable, Optional

import numpy as np
import numpy.typing as npt

__all__ = [
    "G_CODATA_2018",
    "NOISE_CONTENT",
    "RELATIVE_WARNING",
    "__version__",
    "angular_samples",
    "body_field",
    "check_distance",
    "clearances",
    "configuration_names",
    "default_resolution",
    "detector_properties",
    "energy_flow",
    "test_mass_check_distance",
    "test_mass_properties",
    "test_mass_resolution",
    "test_mass_response",
    "test_mass_sweep",
    "field",
    "fit_power_law",
    "gravitational_wave_power",
    "interrupt_all",
    "limits",
    "min_distances",
    "modal_forces",
    "modal_response",
    "paper_resolution",
    "paper_setup",
    "parse_setup",
    "phase_transfer",
    "precision_verdict",
    "rotor_point_counts",
    "rotor_series",
    "series_interpolation_error",
    "setup_to_toml",
    "simulate_jitter",
    "sweep",
    "table2",
    "unresolved",
    "validate_resolution",
    "validate_setup",
]

__version__: str
G_CODATA_2018: float
RELATIVE_WARNING: float
NOISE_CONTENT: float

def paper_setup() -> dict[str, Any]: ...
def parse_setup(text: str) -> dict[str, Any]: ...
def validate_setup(setup: dict[str, Any]) -> None: ...
def setup_to_toml(setup: dict[str, Any]) -> str: ...
def check_distance(setup: dict[str, Any], d0: float) -> None: ...
def min_distances(setup: dict[str, Any]) -> list[float]: ...
def clearances(setup: dict[str, Any], distances: list[float]) -> list[list[float]]: ...
def rotor_point_counts(setup: dict[str, Any], resolution: dict[str, Any]) -> list[int]: ...
def paper_resolution() -> dict[str, Any]: ...
def default_resolution() -> dict[str, Any]: ...
def validate_resolution(resolution: dict[str, Any]) -> None: ...
def configuration_names(bars: int) -> list[str]: ...
def interrupt_all() -> None: ...
def limits() -> dict[str, float]: ...
def detector_properties(setup: dict[str, Any]) -> dict[str, float]: ...
def gravitational_wave_power(setup: dict[str, Any], bar: int, omega: float) -> float: ...
def fit_power_law(x: list[float], y: list[float], method: str) -> tuple[float, float, float]: ...
def sweep(
    setup: dict[str, Any],
    d0: npt.NDArray[np.float64],
    resolution: dict[str, Any],
    configs: list[str],
    harmonics: list[int],
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], object]] = None,
    mode: Optional[str] = None,
    mode_samples: Optional[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]] = None,
    force: bool = False,
    error_bar: Optional[str] = None,
) -> dict[str, Any]: ...
def precision_verdict(
    gamma_abs: npt.NDArray[np.float64],
    error: npt.NDArray[np.float64],
    roundoff: npt.NDArray[np.float64],
    content: npt.NDArray[np.float64],
) -> tuple[Optional[tuple[int, float, bool]], Optional[tuple[int, float, bool]]]: ...
def table2(
    setup: dict[str, Any],
    d0: list[float],
    resolution: dict[str, Any],
    configs: list[str],
    harmonics: list[int],
    method: str,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], object]] = None,
    force: bool = False,
) -> dict[str, Any]: ...
def unresolved(
    setup: dict[str, Any],
    d0: list[float],
    resolution: dict[str, Any],
    configs: list[str],
    harmonics: list[int],
) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.float64], float]: ...
def angular_samples(
    setup: dict[str, Any],
    d0: float,
    resolution: dict[str, Any],
    threads: Optional[int] = None,
    mode: Optional[str] = None,
    mode_samples: Optional[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]] = None,
    force: bool = False,
) -> npt.NDArray[np.float64]: ...
def field(
    setup: dict[str, Any],
    d0: float,
    angles: list[float],
    points: npt.NDArray[np.float64],
    resolution: dict[str, Any],
    threads: Optional[int] = None,
) -> npt.NDArray[np.float64]: ...
def modal_forces(
    setup: dict[str, Any],
    d0: float,
    angles: npt.NDArray[np.float64],
    resolution: dict[str, Any],
    threads: Optional[int] = None,
    force: bool = False,
) -> npt.NDArray[np.float64]: ...
def rotor_series(
    setup: dict[str, Any],
    d0: float,
    resolution: dict[str, Any],
    threads: Optional[int] = None,
    force: bool = False,
    tolerance: Optional[float] = None,
) -> list[dict[str, Any]]: ...
def series_interpolation_error(
    coefficients: npt.NDArray[np.complex128], samples: int
) -> tuple[float, float]: ...
def body_field(
    body: dict[str, Any],
    points: npt.NDArray[np.float64],
    angle: float,
    centre: tuple[float, float, float],
    resolution: dict[str, Any],
    gravitational_constant: float,
    threads: Optional[int] = None,
    force: bool = False,
    yukawa: Optional[dict[str, float]] = None,
) -> npt.NDArray[np.float64]: ...
def phase_transfer(
    omega: npt.NDArray[np.float64], angular_frequency: float, quality_factor: float
) -> npt.NDArray[np.complex128]: ...
def simulate_jitter(
    angular_frequency: float,
    quality_factor: float,
    modal_mass: float,
    force_amplitude: float,
    rms: float,
    noise: str,
    noise_parameter: Optional[float],
    step: float,
    settle: float,
    duration: float,
    seed: int,
    record_every: Optional[int] = None,
) -> dict[str, Any]: ...
def modal_response(
    setup: dict[str, Any],
    forces: npt.NDArray[np.complex128],
    omega: float,
    quality_factors: list[float],
    frequencies: list[Optional[float]],
    pendulum_frequency: float,
    laser_positions: list[float],
    spring_positions: Optional[list[float]] = None,
) -> dict[str, Any]: ...
def energy_flow(
    setup: dict[str, Any], config: str, harmonic: int, coefficient: tuple[float, float]
) -> dict[str, Any]: ...

def test_mass_sweep(
    setup: dict[str, Any],
    d0: list[float],
    resolution: dict[str, Any],
    configs: list[str],
    harmonics: list[int],
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], object]] = None,
    force: bool = False,
    error_estimate: bool = True,
) -> dict[str, Any]: ...
def test_mass_response(
    setup: dict[str, Any],
    coefficients: npt.NDArray[np.complex128],
    harmonics: list[int],
    rotor_frequency: float,
    pendulum_frequency: float = 0.0,
    quality_factor: float = ...,
) -> dict[str, Any]: ...
def test_mass_properties(setup: dict[str, Any]) -> dict[str, Any]: ...
def test_mass_resolution() -> dict[str, Any]: ...
def test_mass_check_distance(setup: dict[str, Any], d0: float) -> None: ...
