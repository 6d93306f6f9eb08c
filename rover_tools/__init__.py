"""Snow-rover tools: terramechanics and wheel design, the truth-model simulator and IDeA.

Everything here is plain Python + numpy (no Qt); the desktop tabs live in :mod:`alps_app.gui`.
"""

__version__ = "0.1.0"
