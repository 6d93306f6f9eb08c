"""GPR processing chain for snow and firn radargrams (thesis section 2.3.2).

Every step is a pure function ``step(rg, **params) -> Radargram`` that returns a new
radargram and appends itself, with its parameters, to the history. Recipes
(:mod:`alps_app.processing.recipe`) chain them from a TOML/JSON description.
"""

from alps_app.lazy_exports import lazy_exports

_EXPORTS = {
    "background_removal": "background",
    "crop_distance": "crop",
    "crop_time": "crop",
    "distance_normalise": "distance",
    "envelope": "envelope",
    "bandpass": "filters",
    "dewow": "filters",
    "agc": "gain",
    "point_gain": "gain",
    "ProcessingCancelled": "recipe",
    "Recipe": "recipe",
    "STEPS": "recipe",
    "apply_recipe": "recipe",
    "list_presets": "recipe",
    "load_recipe": "recipe",
    "recipe_from_dict": "recipe",
    "recipe_from_history": "recipe",
    "save_recipe": "recipe",
    "stack": "stacking",
    "time_zero": "timezero",
}
"""Module of the package holding each public name (imported when the name is read)."""

__getattr__, __all__ = lazy_exports(__name__, _EXPORTS)

# The function shares its module's name: once any import loads the submodule, Python binds the
# package attribute ``envelope`` to the module and the lazy lookup above is never asked.
# Binding the function here keeps ``processing.envelope`` the function whatever came first.
from alps_app.processing.envelope import envelope as envelope  # noqa: E402
