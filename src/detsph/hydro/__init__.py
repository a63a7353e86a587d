"""SPH hydrodynamics schemes, one per module; ``classic`` is the paper's (docs/method.md §2)."""
