"""Workflows above the engine: the studies of the paper's problems (``p1``, ``p2``,
``problems2d``, listed in ``registry``), the verification suite (``verify``), the MK-R
calibration (``calibrate``) and the reuse of finished runs (``reuse``)."""
