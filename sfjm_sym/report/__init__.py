"""Stage 7, report: figures and ``sfjm reproduce`` (report.md, tables, the whole main job)."""
