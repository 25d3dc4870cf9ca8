"""Tabula: synthesize robot programs from what a person says and sketches on a map.

The pipeline runs one way: utterance -> hints (:mod:`tabula.language`), sketch -> waypoints
(:mod:`tabula.sketch`), both with world and domain -> a :class:`~tabula.synthesis.TraceProblem`
solved by a backend (:mod:`tabula.synthesis`) -> traces folded into a program
(:mod:`tabula.program`) that can be verified (:mod:`tabula.verify`).
"""

__version__ = "0.1.0"
