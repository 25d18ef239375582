"""Stage 3b, control: the sliding-mode controller (48)-(53), (57) and the tuning (numbers the paper
does not give, E16).
"""
