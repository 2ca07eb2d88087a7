"""The paper's figures from gravpy: one function per figure, each returning a matplotlib
:class:`~matplotlib.figure.Figure`, each backed by a ``*_data()`` function that returns the
numbers it draws (so they can be checked against the API, and written as CSV or JSON).

=============  ==========================================  ===========================
figure         what it shows                               paper
=============  ==========================================  ===========================
``field``      force density on the detector, with arrows  Fig. 1
``spectrum``   harmonics relative to the static value      Fig. 2a
``distance``   n = 2, 4 amplitude and phase vs d0, fits    Fig. 2b, 2c, Table 2
``phasors``    per-bar modal forces and their sum          Fig. S5, App. A
``prediction`` detector velocity vs d0 with a 95 % band    Fig. 4
``g-estimate`` single G values and their weighted mean     Fig. 5
=============  ==========================================  ===========================

matplotlib is imported only when a figure is drawn (``import gravpy`` stays light), and the
figures are plain :class:`~matplotlib.figure.Figure` objects rendered by the Agg backend: no
pyplot state, no display needed. Colours follow the Okabe-Ito colour-blind-safe palette
(:data:`OKABE_ITO`; grey stands in for its yellow, which is too light for lines on white),
and every configuration also has its own marker.

One module per figure (:mod:`.field`, :mod:`.spectrum`, :mod:`.distance`, :mod:`.phasors`,
:mod:`.prediction`, :mod:`.g_estimate`), the look in :mod:`.style`; everything public is
re-exported here. Modules here import :mod:`gravpy._engine`, :mod:`gravpy.analysis` and
:mod:`gravpy.io`, never :mod:`gravpy.cli`.

>>> import gravpy.plots as gp
>>> data = gp.spectrum_data(d0=0.3)               # the numbers behind Fig. 2a
>>> round(float(data.ratio[2]), 2)                # |F_2| / |F_0|
1.13
>>> fig = gp.spectrum_figure(data=data)
>>> gp.save_figure(fig, "spectrum.png")           # doctest: +SKIP
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

from .distance import DistanceData, distance_data, distance_figure
from .field import FieldData, field_data, field_figure
from .g_estimate import GEstimateData, g_estimate_data, g_estimate_figure
from .phasors import PhasorData, phasor_data, phasor_figure
from .prediction import MeasuredPoint, PredictionData, prediction_data, prediction_figure
from .spectrum import SpectrumData, spectrum_data, spectrum_figure
from .style import OKABE_ITO, config_color, config_marker, save_figure
from .test_mass_force import TestMassForceData, test_mass_force_data, test_mass_force_figure
from .yukawa import YukawaData, read_limit_csv, yukawa_data, yukawa_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = [
    "OKABE_ITO",
    "FIGURES",
    "config_color",
    "config_marker",
    "save_figure",
    "FieldData",
    "field_data",
    "field_figure",
    "SpectrumData",
    "spectrum_data",
    "spectrum_figure",
    "YukawaData",
    "yukawa_data",
    "yukawa_figure",
    "read_limit_csv",
    "TestMassForceData",
    "test_mass_force_data",
    "test_mass_force_figure",
    "DistanceData",
    "distance_data",
    "distance_figure",
    "PhasorData",
    "phasor_data",
    "phasor_figure",
    "MeasuredPoint",
    "PredictionData",
    "prediction_data",
    "prediction_figure",
    "GEstimateData",
    "g_estimate_data",
    "g_estimate_figure",
]

#: name -> (data function, figure function) of every figure.
FIGURES: dict[str, tuple[Callable[..., Any], Callable[..., "Figure"]]] = {
    "field": (field_data, field_figure),
    "spectrum": (spectrum_data, spectrum_figure),
    "distance": (distance_data, distance_figure),
    "phasors": (phasor_data, phasor_figure),
    "prediction": (prediction_data, prediction_figure),
    "g-estimate": (g_estimate_data, g_estimate_figure),
    "test-mass-force": (test_mass_force_data, test_mass_force_figure),
    "yukawa": (yukawa_data, yukawa_figure),
}
