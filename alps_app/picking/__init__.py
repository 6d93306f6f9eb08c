"""Layer picking (thesis section 2.3.3): the tracer, the layer model, edits with undo,
propagation through a transect, geolocated exports and session files. Free of Qt.

Typical use::

    from alps_app.io import read_radargram
    from alps_app.picking import AddLayer, CommandStack, LayerSet, export_layers

    layers = LayerSet(radargram=read_radargram("line_001.DZT"))
    stack = CommandStack()
    stack.push(AddLayer(layers, seed=(0, 412), N=200, H=20, P=4))
    export_layers("line_001_layers.csv", layers)
"""

from alps_app.picking.commands import (
    AddLayer,
    Command,
    CommandStack,
    DeleteLayer,
    ImportLayers,
    MovePoint,
    RetraceRegion,
    SetLayerParams,
    SmoothLayer,
)
from alps_app.picking.editing import smooth_picks
from alps_app.picking.export import (
    CSV_COLUMNS,
    export_layers,
    from_alps_layer_file,
    geojson_collection,
    layer_table,
    read_alps_mat,
    to_alps_layer_file,
    write_alps_mat,
    write_csv,
    write_geojson,
    write_kml,
)
from alps_app.picking.layers import Layer, LayerSet, RadargramRef, TransectLink
from alps_app.picking.propagation import (
    PropagationCancelled,
    propagate_layerset,
    propagate_transect,
)
from alps_app.picking.session import RecoveryEntry, RecoveryStore, load_session, save_session
from alps_app.picking.tracer import (
    PreparedRadargram,
    TraceResult,
    retrace,
    trace_layer,
    trace_layers,
)

__all__ = [
    "CSV_COLUMNS",
    "AddLayer",
    "Command",
    "CommandStack",
    "DeleteLayer",
    "ImportLayers",
    "Layer",
    "LayerSet",
    "MovePoint",
    "PreparedRadargram",
    "PropagationCancelled",
    "RadargramRef",
    "RecoveryEntry",
    "RecoveryStore",
    "RetraceRegion",
    "SetLayerParams",
    "SmoothLayer",
    "TraceResult",
    "TransectLink",
    "export_layers",
    "from_alps_layer_file",
    "geojson_collection",
    "layer_table",
    "load_session",
    "propagate_layerset",
    "propagate_transect",
    "read_alps_mat",
    "retrace",
    "save_session",
    "smooth_picks",
    "to_alps_layer_file",
    "trace_layer",
    "trace_layers",
    "write_alps_mat",
    "write_csv",
    "write_geojson",
    "write_kml",
]
