"""ALPS: the Average-square-difference-function Layer Picking System for polar GPR.

The package is split into a Qt-free core (:mod:`alps_app.io`, :mod:`alps_app.processing`,
:mod:`alps_app.picking`, :mod:`alps_app.cli`) and a thin desktop layer (:mod:`alps_app.gui`).
"""

__version__ = "0.1.0"
