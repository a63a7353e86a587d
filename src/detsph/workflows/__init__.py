"""Workflows above the engine: the studies of the paper's problems (``p1``, ``p2``,
``problems2d``, listed in ``registry``; ``p2_compare``: SPH against the grid code on problem 2,
tracer by tracer), the verification suite (``verify``), the MK-R
calibration (``calibrate``) and the reuse of finished runs (``reuse``)."""
