"""gravpy: dynamic Newtonian gravity between rotating bodies and a resonant detector.

A fast, exact engine (Rust, ``gravkernel``) for the theory of Brack et al., *Dynamic
gravitational excitation of structural resonances in the hertz regime using two rotating bars*.
Conventions: ``docs/design.md`` (x along the detector, y towards the transmitters, CCW angles from +x,
both bars pointing at the detector at t = 0, |F_n| = 2 |c_n|). All quantities are SI.

>>> import gravpy
>>> rows = gravpy.table2()                       # the paper's Table 2
>>> r = gravpy.sweep(d0=[0.3, 0.4], configs=["CW-CCW"], harmonics=[2])
>>> abs(r.velocity[0, 0, 0]) > 1e-8
True
"""

# The public namespace is flat; the packages show the roles (each imports only those before it):
#   _engine   setups, resolution, sweeps, fields, executors, convergence (calls the extension)
#   analysis  fits, Table 2, uncertainty, budget, SDOF fit, G estimate, detector dynamics
#   io        setup files, sweep and measurement CSV, results with provenance
#   plots     one module per figure; matplotlib is imported only when one is drawn
#   cli       the ``gravpy`` command (not imported here)
# Each name is imported on first use, so ``import gravpy`` costs little more than the extension.
import importlib
from typing import TYPE_CHECKING, Any

from ._gravpy import G_CODATA_2018, __version__

from ._engine import interrupts as _interrupts  # noqa: F401  (Ctrl-C reaches running engine calls)

if TYPE_CHECKING:
    from ._engine.convergence import ConvergenceRow, ConvergenceStudy, convergence_study
    from ._engine.body_field import body_field
    from ._engine.fields import field
    from ._engine.resolution import AxisRule, BodyRule, Resolution
    from ._engine.rotor_forces import RotorSeries, modal_forces, rotor_series
    from ._engine.setups import (
        Bar, Cylinder, Detector, Hole, PointBody, Rotor, Sector, Setup, Yukawa, paper_setup,
    )
    from ._engine.test_masses import TestMass, TestMassResponse, TestMassResult, TestMassSetup
    from ._engine.sweep import NumericalAccuracyWarning, SweepResult, sweep
    from .analysis.budget import Budget, BudgetRow, Systematics, measurement_budget, paper_budget
    from .analysis.dynamics.energy import EnergyFlow, energy_flow
    from .analysis.dynamics.jitter import (
        JitterResult,
        JitterTrace,
        phase_cutoff,
        phase_transfer,
        simulate_jitter,
    )
    from .analysis.dynamics.modes import HigherModesResult, ModeResponse, higher_modes, modal_response
    from .analysis.estimate import GEstimate, Measurement, estimate_g, synthetic_campaign
    from .analysis.fits import PowerLawFit, fit_power_law, interpolate_phase
    from .analysis.paper import (
        PAPER_TABLE2,
        TABLE2_DISTANCES,
        SpectrumLine,
        Table2,
        Table2Row,
        gravitational_wave_power,
        spectrum,
        table2,
    )
    from .analysis.sdof import SdofFit, SweepData, fit_sdof, synthetic_sweep
    from .analysis.linear_uncertainty import LinearUncertaintyResult, linear_uncertainty
    from .analysis.uncertainty import UncertainInput, UncertaintyResult, model_uncertainty, paper_inputs
    from .io import (
        load_setup,
        read_measurements_csv,
        read_sweep_csv,
        write_measurements_csv,
        write_sweep_csv,
    )
    from . import plots


#: Where each public name lives; imported on first use (PEP 562), so that ``import gravpy``
#: (and the CLI, which imports only what its command needs) does not pay for all of them.
_LAZY: dict[str, str] = {
    "ConvergenceRow": "._engine.convergence",
    "ConvergenceStudy": "._engine.convergence",
    "convergence_study": "._engine.convergence",
    "body_field": "._engine.body_field",
    "field": "._engine.fields",
    "AxisRule": "._engine.resolution",
    "BodyRule": "._engine.resolution",
    "Resolution": "._engine.resolution",
    "RotorSeries": "._engine.rotor_forces",
    "modal_forces": "._engine.rotor_forces",
    "rotor_series": "._engine.rotor_forces",
    "Bar": "._engine.setups",
    "Cylinder": "._engine.setups",
    "Detector": "._engine.setups",
    "Hole": "._engine.setups",
    "PointBody": "._engine.setups",
    "Rotor": "._engine.setups",
    "Sector": "._engine.setups",
    "TestMass": "._engine.test_masses",
    "TestMassResponse": "._engine.test_masses",
    "TestMassResult": "._engine.test_masses",
    "TestMassSetup": "._engine.test_masses",
    "Setup": "._engine.setups",
    "Yukawa": "._engine.setups",
    "paper_setup": "._engine.setups",
    "NumericalAccuracyWarning": "._engine.sweep",
    "SweepResult": "._engine.sweep",
    "sweep": "._engine.sweep",
    "Budget": ".analysis.budget",
    "BudgetRow": ".analysis.budget",
    "Systematics": ".analysis.budget",
    "measurement_budget": ".analysis.budget",
    "paper_budget": ".analysis.budget",
    "EnergyFlow": ".analysis.dynamics.energy",
    "energy_flow": ".analysis.dynamics.energy",
    "JitterResult": ".analysis.dynamics.jitter",
    "JitterTrace": ".analysis.dynamics.jitter",
    "phase_cutoff": ".analysis.dynamics.jitter",
    "phase_transfer": ".analysis.dynamics.jitter",
    "simulate_jitter": ".analysis.dynamics.jitter",
    "HigherModesResult": ".analysis.dynamics.modes",
    "ModeResponse": ".analysis.dynamics.modes",
    "higher_modes": ".analysis.dynamics.modes",
    "modal_response": ".analysis.dynamics.modes",
    "GEstimate": ".analysis.estimate",
    "Measurement": ".analysis.estimate",
    "estimate_g": ".analysis.estimate",
    "synthetic_campaign": ".analysis.estimate",
    "PowerLawFit": ".analysis.fits",
    "fit_power_law": ".analysis.fits",
    "interpolate_phase": ".analysis.fits",
    "PAPER_TABLE2": ".analysis.paper",
    "TABLE2_DISTANCES": ".analysis.paper",
    "SpectrumLine": ".analysis.paper",
    "Table2": ".analysis.paper",
    "Table2Row": ".analysis.paper",
    "gravitational_wave_power": ".analysis.paper",
    "spectrum": ".analysis.paper",
    "table2": ".analysis.paper",
    "SdofFit": ".analysis.sdof",
    "SweepData": ".analysis.sdof",
    "fit_sdof": ".analysis.sdof",
    "synthetic_sweep": ".analysis.sdof",
    "LinearUncertaintyResult": ".analysis.linear_uncertainty",
    "linear_uncertainty": ".analysis.linear_uncertainty",
    "UncertainInput": ".analysis.uncertainty",
    "UncertaintyResult": ".analysis.uncertainty",
    "model_uncertainty": ".analysis.uncertainty",
    "paper_inputs": ".analysis.uncertainty",
    "load_setup": ".io",
    "read_measurements_csv": ".io",
    "read_sweep_csv": ".io",
    "write_measurements_csv": ".io",
    "write_sweep_csv": ".io",
}


def __getattr__(name: str) -> Any:
    """The public names (and ``gravpy.plots``), imported when first used."""
    if name == "plots":
        return importlib.import_module(".plots", __name__)
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'gravpy' has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | {"plots"})


__all__ = [
    "__version__",
    "G_CODATA_2018",
    "Bar",
    "Cylinder",
    "Sector",
    "Rotor",
    "TestMass",
    "TestMassSetup",
    "TestMassResult",
    "TestMassResponse",
    "Hole",
    "PointBody",
    "BodyRule",
    "Detector",
    "Setup",
    "Yukawa",
    "paper_setup",
    "load_setup",
    "AxisRule",
    "Resolution",
    "SweepResult",
    "sweep",
    "field",
    "body_field",
    "modal_forces",
    "rotor_series",
    "RotorSeries",
    "NumericalAccuracyWarning",
    "ConvergenceRow",
    "ConvergenceStudy",
    "convergence_study",
    "PowerLawFit",
    "fit_power_law",
    "interpolate_phase",
    "PAPER_TABLE2",
    "TABLE2_DISTANCES",
    "Table2Row",
    "Table2",
    "table2",
    "SpectrumLine",
    "spectrum",
    "gravitational_wave_power",
    "UncertainInput",
    "UncertaintyResult",
    "model_uncertainty",
    "paper_inputs",
    "LinearUncertaintyResult",
    "linear_uncertainty",
    "Budget",
    "BudgetRow",
    "Systematics",
    "measurement_budget",
    "paper_budget",
    "SweepData",
    "SdofFit",
    "fit_sdof",
    "read_sweep_csv",
    "write_sweep_csv",
    "synthetic_sweep",
    "Measurement",
    "GEstimate",
    "estimate_g",
    "read_measurements_csv",
    "write_measurements_csv",
    "synthetic_campaign",
    "phase_cutoff",
    "phase_transfer",
    "simulate_jitter",
    "JitterResult",
    "JitterTrace",
    "higher_modes",
    "modal_response",
    "HigherModesResult",
    "ModeResponse",
    "energy_flow",
    "EnergyFlow",
]

# Ctrl-C stops computations on worker threads too (see gravpy._engine.interrupts).
_interrupts.install_sigint_handler()
