"""processing (to be filled)."""
