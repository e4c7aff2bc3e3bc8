"""Writes that never leave a half-written file under the final name: write a temporary file beside
it, flush it to disk, then rename it over the target (``os.replace`` is atomic on POSIX).

A crash (or a kill) during the write leaves the previous file intact and at most a
``.tmp-*`` file beside it, never a truncated model that ``--resume`` or ``evaluate`` would
then trip over.

A Ctrl-C that arrives during a write is held until the write is complete (:func:`defer_interrupt`, which
``train``'s signal handler asks): raised inside ``torch.save``'s zip writer, the interrupt turned into a
``RuntimeError`` from the half-closed archive and a traceback instead of the clean stop and save.
"""

from __future__ import annotations

import os
import tempfile
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

_writes = 0  # writes under way (a write may nest another, e.g. a checkpoint's files)
_held = False  # an interrupt arrived during one


def defer_interrupt() -> bool:
    """For a signal handler: True when a write is under way, in which case the interrupt is held and raised as
    ``KeyboardInterrupt`` once the write is complete; False when the handler should raise it now."""
    global _held
    if _writes:
        _held = True
        return True
    return False


def write_with(path: Path, write: Callable[[Path], Any]) -> Path:
    """Call ``write(temporary path)``, then move the result onto ``path``; returns ``path``."""
    global _writes, _held
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".tmp-{path.name}.", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    _writes += 1
    try:
        write(tmp)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    finally:
        _writes -= 1
    if _held and not _writes:
        _held = False
        raise KeyboardInterrupt
    return path


def write_text(path: Path, text: str) -> Path:
    return write_with(path, lambda tmp: tmp.write_text(text))


def save_model(model: Any, path: Path) -> Path:
    """An SB3 model saved to ``path`` (a .zip) atomically."""

    def save(tmp: Path) -> None:
        with open(tmp, "wb") as f:  # a file object: SB3 would append ".zip" to a path without it
            model.save(f)

    return write_with(path, save)


def is_valid_zip(path: Path) -> bool:
    """True for a complete zip archive (a model or checkpoint written to its end)."""
    try:
        with zipfile.ZipFile(path) as archive:
            return archive.testzip() is None and "policy.pth" in archive.namelist()
    except (zipfile.BadZipFile, OSError, EOFError):
        return False


def model_data(path: Path) -> dict[str, Any] | None:
    """The ``data`` record of an SB3 model zip (its hyperparameters, ``num_timesteps``...), None when unreadable."""
    import json
    import zipfile

    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        return None
    return data if isinstance(data, dict) else None


def saved_steps(path: Path) -> int:
    """``num_timesteps`` an SB3 zip recorded, -1 when it cannot be read."""
    steps = (model_data(path) or {}).get("num_timesteps")
    return int(steps) if isinstance(steps, int) and not isinstance(steps, bool) else -1
