"""io (to be filled)."""
