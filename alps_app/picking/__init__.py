"""picking (to be filled)."""
