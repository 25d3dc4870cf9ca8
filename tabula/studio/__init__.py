"""The studio: a local web page over the library, to draw, speak and see the program (``tabula serve``).

This package is web glue only: :mod:`.app` routes requests to :mod:`tabula.workbench.service` in worker
threads, :mod:`.web` bounds request bodies and turns errors into the CLI's one-line messages, and
``static/`` holds the page (HTML, CSS and JavaScript modules, no build step, nothing fetched from
elsewhere). The API is documented in docs/studio.md.
"""

from __future__ import annotations

from tabula.studio.app import ENDPOINTS, LOOPBACK_HOSTS, create_app, from_environment

__all__ = ["create_app", "from_environment", "ENDPOINTS", "LOOPBACK_HOSTS"]
