"""Widgets, buttons and menu actions of the picking tab (construction only, no behaviour).

:func:`build_actions` and :func:`build_layout` give the tab its ``act_*`` actions, its ``btn``
buttons and its panels, each wired to a slot of the tab or of its file workflow.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (
    QCheckBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QPlainTextEdit,
    QPushButton,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from alps_app.gui.control_panel import DisplaySettings, TracingSettings, side_panel
from alps_app.gui.crossover_panel import CrossoverPanel
from alps_app.gui.flag_navigation import FlagNavigator
from alps_app.gui.interaction import Mode
from alps_app.gui.layer_settings import retrace_all
from alps_app.gui.navigation import mode_action, view_actions
from alps_app.gui.new_layers import NewLayerQueue
from alps_app.gui.typed_seed import TypedSeedControl

if TYPE_CHECKING:
    from alps_app.gui.tabs.picking import PickingTab


def _action(
    tab: QWidget, text: str, slot: Callable[[], Any], shortcut: Any = None, tip: str = ""
) -> QAction:
    action = QAction(text, tab)
    action.triggered.connect(lambda _checked=False: slot())
    if shortcut is not None:
        shortcuts = shortcut if isinstance(shortcut, list) else [shortcut]
        action.setShortcuts([QKeySequence(s) for s in shortcuts])
    if tip:
        action.setStatusTip(tip)
        action.setToolTip(tip)
    return action


def build_actions(tab: PickingTab) -> None:
    """The menu actions of the tab (``tab.act_*``, ``tab.mode_actions``)."""
    std = QKeySequence.StandardKey
    w = tab.workflow

    def a(*args: Any, **kwargs: Any) -> QAction:
        return _action(tab, *args, **kwargs)

    tab.act_open = a("&Load GPR File...", w.choose_files, std.Open, "Open radargrams")
    tab.act_import = a("&Import Layers...", w.choose_layer_file, None, "Import layers")
    tab.act_save = a("&Save Layers", w.save_layers, std.Save, "Save the session")
    tab.act_save_as = a("Save Layers &As...", w.save_layers_as, "Ctrl+Shift+S")
    tab.act_export = a("&Export Layers...", w.export_dialog, "Ctrl+E")
    tab.act_prev = a("&Previous File", w.prev_file, "Ctrl+PgUp")
    tab.act_next = a("&Next File", w.next_file, "Ctrl+PgDown")
    tab.act_propagate_all = a(
        "Propagate to All Following Files",
        w.propagate_all,
        tip="Trace the layers through every following file of the transect and its folder "
        "(opened or not: the sessions of unopened files are written beside them)",
    )
    tab.act_process = a("Apply &Default Recipe", lambda: w.process("default"))
    tab.act_process_file = a("Apply Recipe &File...", w.choose_recipe)
    tab.act_edit_recipe = a("&Edit Recipe...", tab.edit_recipe, "Ctrl+R")
    tab.mode_actions = {
        mode: mode_action(tab, mode, lambda m=mode: tab.set_mode(m)) for mode in Mode
    }
    tab.view_actions = view_actions(
        tab,
        {
            "fit": tab.view.show_current,
            "fit_width": lambda: tab.view.show_current("x"),
            "fit_height": lambda: tab.view.show_current("y"),
            "box_zoom": tab.arm_box_zoom,
        },
    )
    tab.act_shortcuts = a("&Keyboard Shortcuts", tab.show_shortcuts)
    tab.act_escape = a("Cancel Mode", tab.interaction.cancel, "Esc")
    tab.act_apply = a("Retrace Region", tab.interaction.apply, ["Return", "Enter"])
    tab.act_delete = a("Delete Selected Layer", tab.delete_selected, "Delete")
    tab.flag_navigator = FlagNavigator(tab)
    tab.act_next_flag = a(
        "Next Flagged Stretch",
        tab.flag_navigator.next,
        "F",
        tip="Zoom to the next stretch where a layer is flagged for review",
    )
    tab.new_layers = NewLayerQueue(tab)
    w.before_close = tab.new_layers.finish  # new layers being traced land before closing
    tab.act_retrace_all = a(
        "Retrace All Layers &Together",
        lambda: retrace_all(tab),
        tip="Retrace every global layer of the file jointly, through its seeds (one undo step)",
    )
    for action in (tab.act_escape, tab.act_apply, tab.act_delete, tab.act_next_flag):
        action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
        # Enter and Esc act on the radargram only: in the layer table they end a cell edit
        owner = tab.view if action in (tab.act_escape, tab.act_apply) else tab
        owner.addAction(action)


def file_actions(tab: PickingTab) -> list[QAction]:
    """Actions that need an opened file and an idle tab."""
    return [
        tab.act_import,
        tab.act_save,
        tab.act_save_as,
        tab.act_export,
        tab.act_prev,
        tab.act_next,
        tab.act_propagate_all,
        tab.act_process,
        tab.act_process_file,
        tab.act_edit_recipe,
        tab.act_retrace_all,
        *tab.mode_actions.values(),
    ]


def _button(tab: QWidget, text: str, slot: Callable[[], Any]) -> QPushButton:
    button = QPushButton(text, tab)
    button.clicked.connect(lambda _checked=False: slot())
    return button


def build_layout(tab: PickingTab) -> None:
    """Control panel (buttons, settings, mode, processing), radargram, layer table, crossovers
    and map."""
    w = tab.workflow

    def b(text: str, slot: Callable[[], Any]) -> QPushButton:
        return _button(tab, text, slot)

    tab.btn = {
        "load": b("Load GPR File", w.choose_files),
        "import": b("Import Layers", w.choose_layer_file),
        "add": b("Add Layer", lambda: tab.set_mode(Mode.ADD)),
        "delete": b("Delete Layer", lambda: tab.set_mode(Mode.DELETE)),
        "modify": b("Modify Layer", lambda: tab.set_mode(Mode.MODIFY)),
        "smooth": b("Smooth Layer", lambda: tab.set_mode(Mode.SMOOTH)),
        "move": b("Move Point", lambda: tab.set_mode(Mode.MOVE)),
        "prev": b("Prev File", w.prev_file),
        "next": b("Next File", w.next_file),
        "save": b("Save Layers", w.save_layers),
        "save_as": b("Save Layers As", w.save_layers_as),
        "export": b("Export", w.export_dialog),
        "propagate_all": b("Propagate All", w.propagate_all),
    }
    grid = QGridLayout()
    order = [
        ("load", "import"),
        ("add", "delete"),
        ("modify", "smooth"),
        ("prev", "next"),
        ("save", "save_as"),
        ("export", "move"),
        ("propagate_all", None),
    ]
    for key, mode in (
        ("add", Mode.ADD),
        ("delete", Mode.DELETE),
        ("modify", Mode.MODIFY),
        ("smooth", Mode.SMOOTH),
        ("move", Mode.MOVE),
    ):
        tab.btn[key].setToolTip(tab.mode_actions[mode].toolTip())
    tab.btn["propagate_all"].setToolTip(tab.act_propagate_all.toolTip())
    for row, pair in enumerate(order):
        for col, key in enumerate(pair):
            if key is not None:
                grid.addWidget(tab.btn[key], row, col)

    tab.tracing = TracingSettings(tab.settings.default_nhp, tab)
    tab.display = DisplaySettings(tab.settings.colormap, tab)
    tab.view.set_colormap(tab.display.combo_cmap.currentText())

    tab.mode_label = QLabel(tab)
    tab.mode_label.setStyleSheet("font-weight: bold; font-size: 13pt;")
    tab.instructions = QLabel(tab)
    tab.instructions.setWordWrap(True)
    tab.instructions.setMinimumHeight(70)
    tab.instructions.setAlignment(Qt.AlignmentFlag.AlignTop)

    tab.history = QPlainTextEdit(tab)
    tab.history.setReadOnly(True)
    tab.history.setMaximumHeight(110)
    tab.history.setPlaceholderText("Processing history of the current file")
    process_row = QHBoxLayout()
    process_row.addWidget(b("Process (default)", lambda: w.process("default")))
    process_row.addWidget(b("Edit recipe...", tab.edit_recipe))
    tab.raw_toggle = QCheckBox("Show raw data", tab)
    tab.raw_toggle.setToolTip("Switch between the data as read and as last processed (undoable)")
    tab.raw_toggle.toggled.connect(tab.show_raw)

    panel = QWidget(tab)
    pv = QVBoxLayout(panel)
    tab.file_label = QLabel("No file loaded", tab)
    tab.file_label.setWordWrap(True)
    pv.addWidget(tab.file_label)
    pv.addLayout(grid)
    pv.addWidget(tab.tracing)
    pv.addWidget(tab.mode_label)
    pv.addWidget(tab.instructions)
    pv.addWidget(tab.display)
    pv.addWidget(QLabel("Processing", tab))
    pv.addLayout(process_row)
    pv.addWidget(tab.raw_toggle)
    pv.addWidget(tab.history)
    pv.addStretch(1)
    side = side_panel(panel, tab)

    tab.typed_seed = TypedSeedControl(tab, tab)
    tab.typed_seed.follow(None)
    tab.btn["seed_typed"] = tab.typed_seed.button  # enabled with the other buttons
    tab.table_model.modelReset.connect(lambda: tab.typed_seed.follow(tab.table_model.layerset))
    layers = QWidget(tab)
    lv = QVBoxLayout(layers)
    lv.setContentsMargins(0, 0, 0, 0)
    lv.addWidget(tab.table, 1)
    tab.table.setContextMenuPolicy(Qt.ContextMenuPolicy.ActionsContextMenu)
    tab.table.addAction(tab.act_retrace_all)
    lv.addWidget(tab.typed_seed)
    tab.crossovers = CrossoverPanel(tab)
    bottom = QSplitter(Qt.Orientation.Horizontal, tab)
    bottom.addWidget(layers)
    bottom.addWidget(tab.crossovers)
    bottom.addWidget(tab.map)
    bottom.setSizes([420, 500, 240])
    right = QSplitter(Qt.Orientation.Vertical, tab)
    right.addWidget(tab.view)
    right.addWidget(bottom)
    right.setSizes([620, 200])
    outer = QHBoxLayout(tab)
    outer.setContentsMargins(4, 4, 4, 4)
    outer.addWidget(side)
    outer.addWidget(right, 1)
