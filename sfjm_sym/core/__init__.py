"""Foundations every stage uses: errors, validation, the signal table, the fixed-step integrators, JIT
compilation, JSON helpers.
"""
