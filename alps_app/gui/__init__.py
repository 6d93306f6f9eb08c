"""gui (to be filled)."""
