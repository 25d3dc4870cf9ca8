"""The bounded-length encoding of a trace problem, shared by the CP-SAT and Z3 backends.

One mathematics, written once into a small pseudo-Boolean language and emitted to three sinks:
CP-SAT (:mod:`tabula.synthesis.backends.cpsat`), Z3 (:mod:`tabula.synthesis.backends.z3`) and
SMT-LIB 2 text (:mod:`tabula.synthesis.backends.smtlib`, :mod:`tabula.synthesis.backends.export`).
``encodings/README.md`` states it in full. One job a module:

* :mod:`.pb` — the pseudo-Boolean layer: typed keys, the variable pool, formulas, sinks;
* :mod:`.analysis` — reachability, domains, prechecks and the bounds on first-visit positions;
* :mod:`.encoding` — the model at one bound, built by :mod:`.state` (rule 4), :mod:`.progress`
  (rules 1-3), :mod:`.cost` (the objective) and :mod:`.closure` (path, lasso and replay, rejoin);
* :mod:`.tiebreak` — the whole-trace literals of the tie-breaking phase;
* :mod:`.decode` — a solver's model back into a trace, by typed literals;
* :mod:`.driver` — the bound loop and tie-breaking for any solver (:class:`~.driver.SolverRun`).

*Objective.* ``cost * M + length`` (``M`` above every representable length). Then, with cost and
length fixed, the lexicographically smallest whole trace in candidate order (docs/semantics.md,
"Tie-breaking", A*'s answer).
"""
