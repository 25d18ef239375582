"""Stage 1, the plant: parameters (Table 1, presets), the flexible-joint model of eqs (1)-(4) and
Remark 3, Δf of (3), the printed numbers of Sec. IV.
"""
