"""The ALPS desktop application (PySide6 + pyqtgraph).

A thin layer over the core: :mod:`alps_app.gui.app` is the ``alps`` entry point,
:mod:`alps_app.gui.main_window` the window, :mod:`alps_app.gui.tabs` its tabs (layer picking and
the rover tools) and :mod:`alps_app.gui.common` the pieces they share. Every edit of layers goes
through the core's command objects; the GUI computes nothing of its own.
"""
