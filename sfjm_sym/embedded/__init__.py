"""Sampled (1 kHz) forms of the controller and plant and the registry of what the C and FMU emitters generate."""
