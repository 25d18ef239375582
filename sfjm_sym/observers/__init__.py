"""Stage 3a, observers: the paper's composite observer (22)-(25), (47) and the implementable observer of measured signals."""
