"""The studio: a local web page over the library, to draw, speak and see the program (``tabula serve``).

This package is web glue only: :mod:`.app` routes requests to :mod:`tabula.workbench.service` in worker
threads, :mod:`.web` bounds request bodies and turns errors into the CLI's one-line messages, and
``static/`` holds the page (HTML, CSS and JavaScript modules, no build step, nothing fetched from
elsewhere). The API is documented in docs/studio.md.
"""

from __future__ import annotations

__all__ = ["create_app", "from_environment", "ENDPOINTS", "LOOPBACK_HOSTS"]


def __getattr__(name: str):
    """The app's names, imported on first use: the CLI loads ``tabula.studio.command`` for every command, and
    a cold ``tabula synthesize`` should not pay for Starlette and the workbench."""
    if name in __all__:
        from tabula.studio import app

        return getattr(app, name)
    raise AttributeError(f"module 'tabula.studio' has no attribute {name!r}")
