"""One module per ``tabula`` subcommand: ``add_arguments(parser)`` and ``run(args) -> int``.

Command modules import heavy libraries (solvers, WordNet) inside ``run`` only, so that
``tabula --help`` and a cold ``tabula synthesize`` stay fast.
"""
