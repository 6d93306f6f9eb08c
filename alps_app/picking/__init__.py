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

from alps_app.lazy_exports import lazy_exports

_EXPORTS = {
    "AddLayer": "commands",
    "AddLayers": "commands",
    "Command": "commands",
    "CommandStack": "commands",
    "DeleteLayer": "commands",
    "ImportLayers": "commands",
    "MovePoint": "commands",
    "RetraceAllLayers": "commands",
    "RetraceRegion": "commands",
    "SetLayerParams": "commands",
    "SmoothLayer": "commands",
    "smooth_picks": "editing",
    "CSV_COLUMNS": "export",
    "export_layers": "export",
    "from_alps_layer_file": "export",
    "geojson_collection": "export",
    "layer_table": "export",
    "read_alps_mat": "export",
    "to_alps_layer_file": "export",
    "write_alps_mat": "export",
    "write_csv": "export",
    "write_geojson": "export",
    "write_kml": "export",
    "Layer": "layers",
    "LayerSet": "layers",
    "RadargramRef": "layers",
    "TransectLink": "layers",
    "PropagationCancelled": "propagation",
    "propagate_layerset": "propagation",
    "propagate_transect": "propagation",
    "RecoveryEntry": "session",
    "RecoveryStore": "session",
    "load_session": "session",
    "save_session": "session",
    "PreparedRadargram": "tracer",
    "TraceResult": "tracer",
    "retrace": "tracer",
    "trace_layer": "tracer",
    "trace_layers": "tracer",
}
"""Module of the package holding each public name (imported when the name is read)."""

__getattr__, __all__ = lazy_exports(__name__, _EXPORTS)
