"""Higher modes and suspension (paper App. B).

:func:`higher_modes` superposes the first three in-plane bending modes and the rigid
translation and rotation, each with its own Q (paper: 45000, 381, 5150, 2900), hung on two
springs at the nodes of mode 1 tuned to the measured 858.3 mHz pendulum, and reports each
mode's response at the three laser positions and the error the higher modes make in the
bending amplitude extracted as the paper does (three-point linear combination assuming
U_b1 plus the two rigid motions). The paper does not give the laser positions; the default
x = 0, L/2, L reproduces its factor 0.58 by which the combination reduces the lasers'
uncertainty (Sec. MU), and being symmetric it cannot see the antisymmetric mode 2.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Mapping, Optional, Sequence

import numpy as np

from ..._engine.arrays import ComplexArray
from ..._engine.arguments import checked
from ... import _gravpy
from ..._engine.resolution import Resolution
from ..._engine.setups import Setup, paper_setup
from ..._engine.sweep import sweep
from ._checks import checked_integer, checked_real
from ...errors import InvalidValueError, ModeError, OutOfRangeError

__all__ = [
    "MODE_NAMES",
    "PAPER_QUALITY_FACTORS",
    "PAPER_PENDULUM_FREQUENCY",
    "ModeResponse",
    "HigherModesResult",
    "modal_response",
    "higher_modes",
]


#: The detector modes of the modal superposition, in order.
MODE_NAMES: tuple[str, ...] = ("bending1", "bending2", "bending3", "translation", "rotation")

#: The paper's measured Q factors (App. B). ``bending1`` defaults to the setup's own Q
#: (44819 for the paper; App. B quotes 45000).
PAPER_QUALITY_FACTORS: dict[str, float] = {
    "bending1": 45000.0,
    "bending2": 381.0,
    "bending3": 5150.0,
    "translation": 2900.0,
    "rotation": 2900.0,
}

#: The measured translational pendulum frequency of the suspended beam, Hz (App. B).
PAPER_PENDULUM_FREQUENCY: float = 0.8583


@dataclass(frozen=True)
class ModeResponse:
    """One mode of the superposition at the excitation frequency.

    Attributes
    ----------
    name : str
        ``bending1`` .. ``rotation``.
    modal_mass : float
        kg (M/4 for the bending modes, M, M/3 for translation and rotation).
    quality_factor : float
        Its Q.
    frequency : float
        Its frequency on the springs, sqrt(K_ii / m_i) / (2 pi), Hz.
    force : complex
        Complex modal force amplitude F_i = 2 c_n (force Re(F e^{i omega t})), N.
    amplitude : complex
        Modal amplitude q_i, m.
    laser_displacement : complex ndarray
        q_i U_i(x_p) at the three lasers, m.
    laser_velocity : complex ndarray
        i omega q_i U_i(x_p), m/s.
    leakage : float
        Weight of this mode in the extracted bending amplitude per unit q_i.
    contribution : complex
        leakage * q_i / q_1: its share of the extracted bending amplitude.
    """

    name: str
    modal_mass: float
    quality_factor: float
    frequency: float
    force: complex
    amplitude: complex
    laser_displacement: ComplexArray
    laser_velocity: ComplexArray
    leakage: float
    contribution: complex


@dataclass(frozen=True)
class HigherModesResult:
    """Outcome of :func:`higher_modes` / :func:`modal_response`.

    Attributes
    ----------
    omega : float
        Excitation angular frequency, rad/s.
    modes : tuple of ModeResponse
        In :data:`MODE_NAMES` order.
    laser_positions, spring_positions : tuple of float
        m.
    spring_stiffness : float
        Stiffness of each spring, N/m (tuned to the pendulum frequency).
    natural_frequencies : tuple of (float, str)
        Undamped natural frequencies (Hz) of the suspended beam with the dominant mode.
    laser_uncertainty_factor : float
        How the three-point combination scales a common relative laser uncertainty (paper: 0.58).
    extracted : tuple of complex
        Bending, translation and rotation amplitudes from the three lasers, m.
    bending_error : complex
        extracted bending / q_1 - 1 with the modal Q factors.
    bending_error_equal_damping : complex
        The same with every Q equal to Q1 (the paper's comparison).
    single_mode_bending : complex
        q_1 of the SDOF model of Eq. 2, m.
    d0, config, harmonic : optional
        Where the modal forces came from (``None`` for user-given forces).
    """

    omega: float
    modes: tuple[ModeResponse, ...]
    laser_positions: tuple[float, ...]
    spring_positions: tuple[float, ...]
    spring_stiffness: float
    natural_frequencies: tuple[tuple[float, str], ...]
    laser_uncertainty_factor: float
    extracted: tuple[complex, ...]
    bending_error: complex
    bending_error_equal_damping: complex
    single_mode_bending: complex
    d0: Optional[float] = None
    config: Optional[str] = None
    harmonic: Optional[int] = None

    @property
    def higher_mode_error(self) -> float:
        """|extracted bending / q_1 - 1|: the relative error the higher modes make."""
        return abs(self.bending_error)

    @property
    def laser_higher_mode_share(self) -> tuple[float, ...]:
        """At each laser, |signal of bending2 + bending3| / |signal of bending1|.

        What the higher modes add to each laser's raw signal; the three-point combination then
        removes part of it (all of an antisymmetric mode's for symmetric lasers).
        """
        b1 = self.modes[0].laser_displacement
        higher = self.modes[1].laser_displacement + self.modes[2].laser_displacement
        return tuple(float(abs(h) / abs(b)) if b != 0 else math.inf for h, b in zip(higher, b1))

    def mode(self, name: str) -> ModeResponse:
        """The response of mode ``name``."""
        for m in self.modes:
            if m.name == name:
                return m
        raise ModeError(f"mode = {name!r} is not allowed: it must be one of {', '.join(MODE_NAMES)}")

    def to_dict(self) -> dict[str, Any]:
        """The CLI's ``modes --json`` keys (magnitudes and phases in degrees)."""
        e = self.bending_error
        eq = self.bending_error_equal_damping
        return {
            "d0": self.d0,
            "config": self.config,
            "harmonic": self.harmonic,
            "excitation_hz": self.omega / (2.0 * math.pi),
            "laser_positions": list(self.laser_positions),
            "spring_positions": list(self.spring_positions),
            "spring_stiffness": self.spring_stiffness,
            "natural_frequencies_hz": [{"frequency": f, "mode": n} for f, n in self.natural_frequencies],
            "laser_uncertainty_factor": self.laser_uncertainty_factor,
            "bending_error_rel": abs(e),
            "bending_amplitude_error_rel": abs(1.0 + e) - 1.0,
            "bending_phase_error_deg": math.degrees(np.angle(1.0 + e)),
            "bending_error_rel_equal_damping": abs(eq),
            "bending_amplitude": abs(self.extracted[0]),
            "laser_higher_mode_share": list(self.laser_higher_mode_share),
            "modes": [
                {
                    "mode": m.name,
                    "frequency_hz": m.frequency,
                    "quality_factor": m.quality_factor,
                    "force_abs": abs(m.force),
                    "amplitude_abs": abs(m.amplitude),
                    "laser_displacement_abs": np.abs(m.laser_displacement).tolist(),
                    "laser_velocity_abs": np.abs(m.laser_velocity).tolist(),
                    "leakage": m.leakage,
                    "contribution_rel": abs(m.contribution),
                }
                for m in self.modes
            ],
        }


def _modal_inputs(
    setup: Setup,
    quality_factors: Optional[Mapping[str, float]],
    frequencies: Optional[Mapping[str, float]],
) -> tuple[list[float], list[Optional[float]]]:
    q = dict(PAPER_QUALITY_FACTORS)
    q["bending1"] = setup.detector.quality_factor
    for name, value in (quality_factors or {}).items():
        if name not in MODE_NAMES:
            raise ModeError(f"quality_factors[{name!r}] is not allowed: modes are {', '.join(MODE_NAMES)}")
        q[name] = checked_real(f"quality_factors[{name!r}]", value, positive=True)
    f: list[Optional[float]] = [None, None, None]
    for name, value in (frequencies or {}).items():
        if name not in MODE_NAMES[:3]:
            raise InvalidValueError(
                f"frequencies[{name!r}] is not allowed: only bending1, bending2, bending3 have a "
                "prescribable frequency (the rigid-body ones follow from the springs)"
            )
        f[MODE_NAMES.index(name)] = checked_real(f"frequencies[{name!r}]", value, positive=True)
    return [q[n] for n in MODE_NAMES], f


@checked
def modal_response(
    forces: Mapping[str, complex],
    setup: Optional[Setup] = None,
    *,
    omega: Optional[float] = None,
    quality_factors: Optional[Mapping[str, float]] = None,
    frequencies: Optional[Mapping[str, float]] = None,
    pendulum_frequency: float = PAPER_PENDULUM_FREQUENCY,
    laser_positions: Optional[Sequence[float]] = None,
    spring_positions: Optional[Sequence[float]] = None,
) -> HigherModesResult:
    """Steady-state modal superposition for given modal forces (paper App. B).

    Solves (K - omega^2 M + i omega C) q = F for bending1..3, translation and rotation, with
    M = diag(modal masses), K = diag(m_i omega_i^2) + k sum_s U_i(x_s) U_j(x_s) (springs along
    y) and modal damping C = diag(m_i Omega_i / Q_i), then extracts the bending amplitude from
    the three lasers as the paper does.

    Parameters
    ----------
    forces : mapping of str to complex
        Complex modal force amplitudes F_i (force Re(F_i e^{i omega t}), i.e. 2 c_n), N, by mode
        name; missing modes get 0.
    setup : Setup, optional
        The experiment (the paper's when omitted).
    omega : float, optional
        Excitation angular frequency, rad/s (default: the setup's omega0).
    quality_factors : mapping, optional
        Q by mode name, overriding the defaults (bending1: the setup's Q; 381, 5150, 2900, 2900).
    frequencies : mapping, optional
        Frequencies of bending1..3 on the springs, Hz (default: the setup's f0 and the
        free-free (beta_k/beta_1)^2 f0 plus the springs). Set ``{"bending2": f0}`` to move mode
        2 onto the excitation frequency.
    pendulum_frequency : float
        Translational pendulum frequency the springs are tuned to, Hz (paper: 0.8583).
    laser_positions : sequence of 3 float, optional
        Laser positions along the beam, m (default 0, L/2, L: not given in the paper).
    spring_positions : sequence of float, optional
        Spring positions, m (default: the nodes of mode 1).

    Returns
    -------
    HigherModesResult
    """
    s = setup if setup is not None else paper_setup()
    q, f = _modal_inputs(s, quality_factors, frequencies)
    w = s.angular_frequency if omega is None else checked_real("omega", omega, positive=True)
    values = []
    for name in forces:
        if name not in MODE_NAMES:
            raise ModeError(f"forces[{name!r}] is not allowed: modes are {', '.join(MODE_NAMES)}")
    for name in MODE_NAMES:
        v = complex(forces.get(name, 0.0))
        if not (math.isfinite(v.real) and math.isfinite(v.imag)):
            raise OutOfRangeError(f"forces[{name!r}] = {v} is not allowed: it must be finite (N)")
        values.append(v)
    length = s.detector.length
    lasers = [0.0, 0.5 * length, length] if laser_positions is None else [
        checked_real("laser_positions", x) for x in laser_positions
    ]
    if len(lasers) != 3:
        raise InvalidValueError(f"laser_positions has {len(lasers)} values: it must have exactly 3 (m)")
    springs = None if spring_positions is None else [checked_real("spring_positions", x) for x in spring_positions]
    raw = _gravpy.modal_response(
        s.to_dict(),
        np.asarray(values, dtype=np.complex128),
        w,
        q,
        f,
        checked_real("pendulum_frequency", pendulum_frequency, positive=True),
        lasers,
        springs,
    )
    modal, equal = raw["modal"], raw["equal_damping"]
    masses = raw["modal_masses"]
    k = float(raw["spring_stiffness"])
    modes = []
    for i, name in enumerate(MODE_NAMES):
        omega_i = float(raw["suspended_angular_frequencies"][i])
        disp = np.asarray(modal["laser_displacements"][i], dtype=np.complex128)
        modes.append(
            ModeResponse(
                name=name,
                modal_mass=float(masses[i]),
                quality_factor=float(raw["quality_factors"][i]),
                frequency=omega_i / (2.0 * math.pi),
                force=values[i],
                amplitude=complex(modal["amplitudes"][i]),
                laser_displacement=disp,
                laser_velocity=1j * w * disp,
                leakage=float(modal["leakage"][i]),
                contribution=complex(modal["contributions"][i]),
            )
        )
    return HigherModesResult(
        omega=w,
        modes=tuple(modes),
        laser_positions=tuple(float(x) for x in raw["laser_positions"]),
        spring_positions=tuple(float(x) for x in raw["spring_positions"]),
        spring_stiffness=k,
        natural_frequencies=tuple(
            (float(fr), str(n)) for fr, n in zip(raw["natural_frequencies"], raw["natural_dominant"])
        ),
        laser_uncertainty_factor=float(raw["laser_uncertainty_factor"]),
        extracted=tuple(complex(z) for z in modal["extracted"]),
        bending_error=complex(*modal["bending_error"]),
        bending_error_equal_damping=complex(*equal["bending_error"]),
        single_mode_bending=complex(*modal["single_mode_bending"]),
    )


@checked
def higher_modes(
    setup: Optional[Setup] = None,
    d0: float = 0.296,
    *,
    config: str = "CW-CCW",
    harmonic: int = 2,
    quality_factors: Optional[Mapping[str, float]] = None,
    frequencies: Optional[Mapping[str, float]] = None,
    pendulum_frequency: float = PAPER_PENDULUM_FREQUENCY,
    laser_positions: Optional[Sequence[float]] = None,
    spring_positions: Optional[Sequence[float]] = None,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> HigherModesResult:
    """Higher-mode and suspension check at the excitation frequency (paper App. B).

    Computes the gravitational modal force of harmonic ``harmonic`` on every mode with
    :func:`gravpy.sweep` (``mode=...``), then :func:`modal_response` at omega0.

    Parameters
    ----------
    setup : Setup, optional
        The experiment (the paper's when omitted).
    d0 : float
        Distance, m.
    config : str
        Rotation configuration (default ``"CW-CCW"``).
    harmonic : int
        Harmonic n (the bars turn at omega0 / n).
    quality_factors, frequencies, pendulum_frequency, laser_positions, spring_positions
        As in :func:`modal_response`.
    resolution : Resolution, optional
        Numerical resolution of the modal forces.
    threads : int, optional
        Worker threads.

    Returns
    -------
    HigherModesResult
    """
    s = setup if setup is not None else paper_setup()
    n = checked_integer("harmonic", harmonic, 1)
    forces: dict[str, complex] = {}
    for name in MODE_NAMES:
        r = sweep(s, [d0], configs=[config], harmonics=[n], resolution=resolution, threads=threads, mode=name)
        forces[name] = 2.0 * complex(r.coefficient[0, 0, 0])
    if forces.get("bending1", 1.0) == 0:
        raise InvalidValueError(
            f"harmonic = {n} does not drive the first bending mode in this setup (half-turn-"
            "symmetric bodies drive even harmonics only): no bending amplitude to compare with"
        )
    result = modal_response(
        forces,
        s,
        quality_factors=quality_factors,
        frequencies=frequencies,
        pendulum_frequency=pendulum_frequency,
        laser_positions=laser_positions,
        spring_positions=spring_positions,
    )
    return dataclasses.replace(result, d0=float(d0), config=config, harmonic=n)
