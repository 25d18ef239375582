"""Bounds on the work one call may ask for, each named in the error it raises.

A scenario or option past one of these limits is refused with one line naming the limit and the
value, before any expression is built or any C is written (never ``std::bad_alloc`` after minutes).

* :data:`MAX_SAMPLES_PER_RUN`: fixed-step samples of one simulation (t_end / dt); the logged
  signals of a run are held in memory (about 40 doubles a sample);
* :data:`MAX_T_END`: a scenario's horizon, s (:data:`MAX_SAMPLES_PER_RUN` samples at 1 kHz);
* :data:`MAX_SEGMENTS_PER_SIGNAL`: segments of one piecewise signal (each becomes branches of the
  generated C: 10 000 segments made a 6 MB file that took gcc minutes);
* :data:`MAX_TERMS_PER_SEGMENT`: terms of one segment.
"""

from __future__ import annotations

__all__ = ["MAX_SAMPLES_PER_RUN", "MAX_SEGMENTS_PER_SIGNAL", "MAX_TERMS_PER_SEGMENT", "MAX_T_END"]

MAX_SAMPLES_PER_RUN: int = 1_000_000
MAX_T_END: float = 1000.0
MAX_SEGMENTS_PER_SIGNAL: int = 256
MAX_TERMS_PER_SEGMENT: int = 32
