"""Stage 4, synthesis (observer design): LMI (31) and its certificate, the salvage and implementable
observer designs, gains files.
"""
