"""The one way every command-line tool of the project ends: a result, a one-line error, or an interruption.

``return run_cli("evaluate", lambda: body(args), interrupted="the episodes finished so far are written")``:
the project's own errors (:class:`~sumo_env.errors.SumoEnvError`) become ``<prog>: error: <one line>`` on stderr
and exit status 2; Ctrl-C becomes status 130, with what was kept said when ``interrupted`` says it.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from sumo_env.errors import SumoEnvError

#: Exit statuses: a refused input (argparse's own), an interruption (128 + SIGINT).
INPUT_ERROR = 2
INTERRUPTED = 130


def one_line(exc: BaseException, limit: int = 500) -> str:
    """The message of ``exc`` on one line (whitespace folded), cut to ``limit`` characters."""
    return " ".join(str(exc).split())[:limit] or type(exc).__name__


def run_cli(prog: str, body: Callable[[], int | None], interrupted: str | None = None) -> int:
    """Run ``body`` (its exit status, None for 0) and turn the project's errors and Ctrl-C into exit statuses."""
    try:
        code = body()
    except SumoEnvError as exc:
        print(f"{prog}: error: {one_line(exc)}", file=sys.stderr)
        return INPUT_ERROR
    except KeyboardInterrupt:
        if interrupted:
            print(f"{prog}: interrupted: {interrupted}", file=sys.stderr)
        return INTERRUPTED
    return 0 if code is None else code
