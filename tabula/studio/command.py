"""The ``tabula serve`` command (it lives beside the studio it starts; :mod:`tabula.cli` dispatches to it).

Start the studio: a web page to draw a map's regions, record utterances and sketches, and see the program.

Listens on 127.0.0.1 (this machine only) unless --host says otherwise; the page is at
http://HOST:PORT/. With CASE the page opens that case (its map and domain file are read once, here).
The studio has no login: bound to another address, anyone who can reach it can use it. Ctrl-C stops it.
"""

from __future__ import annotations

import argparse
import ipaddress
import sys
from pathlib import Path



def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", nargs="?", help="case file to open on the page (Tabula format)")
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on (default: 127.0.0.1, this machine only)")
    parser.add_argument("--port", type=int, default=8765, help="port to listen on (default: 8765)")


def is_loopback(host: str) -> bool:
    """Whether ``host`` is reachable from this machine only (127.0.0.0/8, ::1, localhost)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def run(args: argparse.Namespace) -> int:
    import uvicorn

    from tabula.errors import InputError
    from tabula.studio.app import LOOPBACK_HOSTS, create_app
    from tabula.workbench import Store
    from tabula.workbench.cases import open_case_file

    if not 0 < args.port < 65536:
        raise InputError("--port", args.port, "must be a port number from 1 to 65535")
    store = Store()
    initial = open_case_file(str(Path(args.case).resolve()), store) if args.case else None  # bad input: exit 2 now
    local = is_loopback(args.host)
    if not local:
        print(f"tabula serve: warning: listening on {args.host}, not only on this machine: anyone who can reach "
              f"port {args.port} can use the studio, which has no login (use --host 127.0.0.1 to keep it local)",
              file=sys.stderr)
    app = create_app(store, initial, allowed_hosts=(*LOOPBACK_HOSTS, args.host) if local else None)
    shown = f"[{args.host}]" if ":" in args.host else args.host
    print(f"tabula serve: the studio is at http://{shown}:{args.port}/ (Ctrl-C stops it)", file=sys.stderr)
    uvicorn.run(app, host=args.host, port=args.port, log_level="warning")
    return 0
