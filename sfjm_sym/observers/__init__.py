"""Stage 3a, observers: the paper's composite observer (22)-(25), (47) and the implementable observer of
measured signals (its +0.5-zero limit and its open-loop run on Case 2)."""
