"""Humanoid demos (placeholder until the humanoid branch is merged)."""
