"""Synthesis backends: astar (reference), cpsat, z3; see tabula.synthesis.registry."""
