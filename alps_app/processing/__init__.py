"""GPR processing chain for snow and firn radargrams (thesis section 2.3.2).

Every step is a pure function ``step(rg, **params) -> Radargram`` that returns a new
radargram and appends itself, with its parameters, to the history. Recipes
(:mod:`alps_app.processing.recipe`) chain them from a TOML/JSON description.
"""

from alps_app.processing.background import background_removal
from alps_app.processing.crop import crop_distance, crop_time
from alps_app.processing.distance import distance_normalise
from alps_app.processing.envelope import envelope
from alps_app.processing.filters import bandpass, dewow
from alps_app.processing.gain import agc, point_gain
from alps_app.processing.recipe import (
    STEPS,
    ProcessingCancelled,
    Recipe,
    apply_recipe,
    list_presets,
    load_recipe,
    recipe_from_dict,
    recipe_from_history,
    save_recipe,
)
from alps_app.processing.stacking import stack
from alps_app.processing.timezero import time_zero

__all__ = [
    "STEPS",
    "ProcessingCancelled",
    "Recipe",
    "agc",
    "apply_recipe",
    "background_removal",
    "bandpass",
    "crop_distance",
    "crop_time",
    "dewow",
    "distance_normalise",
    "envelope",
    "list_presets",
    "load_recipe",
    "point_gain",
    "recipe_from_dict",
    "recipe_from_history",
    "save_recipe",
    "stack",
    "time_zero",
]
