"""terramechanics (to be filled)."""
