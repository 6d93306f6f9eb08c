"""simulation (to be filled)."""
