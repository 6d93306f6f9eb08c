"""idea (to be filled)."""
