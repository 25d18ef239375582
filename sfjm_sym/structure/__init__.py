"""Stage 2, structure: Theorem 1's transformations (5)-(17), the augmented systems (18)-(21), solvability
(Remark 9, (26)) and every check of ``sfjm verify``."""
