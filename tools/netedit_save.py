"""Produce sumo_env/networks/netedit/netedit.net.xml with netedit itself, headless (Xvfb + xdotool).

The design below (four arms at irregular angles and of unequal lengths, a ring of radius
22 m drawn as plain edges *without* a ``<roundabout>`` element) is loaded into netedit,
netedit computes the network (F5, which also guesses the roundabout) and saves it through
File > Save Network As..., exactly as a user would. The saved file is committed; nothing
about it is rewritten afterwards, so the project is tested on netedit's own output.

Needs ``Xvfb`` and ``xdotool`` (Debian packages ``xvfb`` and ``xdotool``). Pixel offsets of
the menu entries are those of netedit 1.28 at the window size below; a screenshot is
saved beside the output when a step fails.

Usage::

    python -m tools.netedit_save [--out sumo_env/networks/netedit/netedit.net.xml]
"""

from __future__ import annotations

import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "sumo_env" / "networks" / "netedit" / "netedit.net.xml"

RADIUS = 22.0
#: (arm angle in degrees, arm length in metres, speed limit in m/s) of each arm
ARMS = ((10.0, 90.0, 13.89), (95.0, 70.0, 11.11), (190.0, 110.0, 13.89), (265.0, 80.0, 11.11))
RING_SPEED = 8.33
WINDOW = (1000, 800)
FILE_MENU = (31, 14)  # offsets from the window's top-left corner (netedit 1.28, default font)
SAVE_AS_ITEM = (96, 252)


def design(folder: Path) -> list[str]:
    """Write the plain-XML design into ``folder``; netedit's input arguments."""
    nodes, edges = [], []
    for i, (angle, length, speed) in enumerate(ARMS):
        a = math.radians(angle)
        rx, ry = RADIUS * math.cos(a), RADIUS * math.sin(a)
        ax, ay = (RADIUS + length) * math.cos(a), (RADIUS + length) * math.sin(a)
        nodes.append(f'    <node id="j{i}" x="{rx:.2f}" y="{ry:.2f}" type="priority"/>')
        nodes.append(f'    <node id="t{i}" x="{ax:.2f}" y="{ay:.2f}" type="dead_end"/>')
        edges.append(f'    <edge id="a{i}in" from="t{i}" to="j{i}" numLanes="1" speed="{speed}" priority="1"/>')
        edges.append(f'    <edge id="a{i}out" from="j{i}" to="t{i}" numLanes="1" speed="{speed}" priority="1"/>')
    for i in range(len(ARMS)):  # counter-clockwise ring segments with arc shapes
        a0, a1 = math.radians(ARMS[i][0]), math.radians(ARMS[(i + 1) % len(ARMS)][0])
        if a1 <= a0:
            a1 += 2 * math.pi
        n = max(2, int((a1 - a0) / math.radians(10)))
        angles = [a0 + (a1 - a0) * k / n for k in range(n + 1)]
        shape = " ".join(f"{RADIUS * math.cos(a):.2f},{RADIUS * math.sin(a):.2f}" for a in angles)
        edges.append(
            f'    <edge id="c{i}" from="j{i}" to="j{(i + 1) % len(ARMS)}" numLanes="1" speed="{RING_SPEED}" '
            f'priority="2" shape="{shape}"/>'
        )
    (folder / "design.nod.xml").write_text("<nodes>\n" + "\n".join(nodes) + "\n</nodes>\n")
    (folder / "design.edg.xml").write_text("<edges>\n" + "\n".join(edges) + "\n</edges>\n")
    return [
        "-n",
        "design.nod.xml",
        "-e",
        "design.edg.xml",
        "--default.lanewidth",
        "3.5",
        "--junctions.internal-link-detail",
        "10",
    ]


def xdo(*args: str) -> str:
    return subprocess.run(["xdotool", *args], capture_output=True, text=True, check=False).stdout.strip()


def wait_window(name: str, timeout: float) -> str:
    deadline = time.time() + timeout
    while time.time() < deadline:
        found = xdo("search", "--onlyvisible", "--name", name).split()
        if found:
            return found[0]
        time.sleep(0.3)
    raise RuntimeError(f"no window named {name!r} after {timeout:.0f} s")


def screenshot(display: str, path: Path) -> None:
    try:
        from PIL import ImageGrab

        ImageGrab.grab(xdisplay=display).save(path)
        print(f"screenshot: {path}", file=sys.stderr)
    except Exception as exc:  # noqa: BLE001 - a diagnostic only
        print(f"no screenshot ({exc})", file=sys.stderr)


def netedit_exe() -> str:
    exe = shutil.which("netedit")
    if exe is None:
        import sumo

        exe = str(Path(sumo.SUMO_HOME) / "bin" / "netedit")
    return exe


def save_with_netedit(out: Path, display: str) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        args = design(Path(tmp))
        os.environ["DISPLAY"] = display  # for netedit and every xdotool call
        cmd = [netedit_exe(), *args, "--window-size", f"{WINDOW[0]},{WINDOW[1]}", "--window-pos", "0,0"]
        proc = subprocess.Popen(cmd, cwd=tmp, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            win = wait_window("netedit", 60)
            time.sleep(3)  # loading
            xdo("mousemove", str(WINDOW[0] // 2), str(WINDOW[1] // 2), "click", "1")  # focus the canvas
            xdo("key", "F5")  # compute the network (junctions, the guessed roundabout)
            time.sleep(2)
            geo = dict(line.split("=") for line in xdo("getwindowgeometry", "--shell", win).splitlines())
            x, y = int(geo["X"]), int(geo["Y"])
            for dx, dy in (FILE_MENU, SAVE_AS_ITEM):  # FOX menus want the pointer to rest before the click
                xdo("mousemove", str(x + dx), str(y + dy))
                time.sleep(0.5)
                xdo("click", "1")
                time.sleep(1)
            dialog = wait_window("Save network file as", 10)
            xdo("windowfocus", dialog)
            time.sleep(0.5)
            xdo("type", "--delay", "20", str(out))
            xdo("key", "Return")
            deadline = time.time() + 20
            while time.time() < deadline and not (out.exists() and out.read_text().rstrip().endswith("</net>")):
                time.sleep(0.3)
            if not out.exists():
                raise RuntimeError(f"netedit did not write {out}")
        except RuntimeError:
            screenshot(display, out.with_suffix(".png"))
            raise
        finally:
            proc.terminate()
            proc.wait(10)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.netedit_save", description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help="network file netedit saves (default: the shipped one)")
    p.add_argument("--display", default=":97", help="X display for the Xvfb this script starts")
    args = p.parse_args(argv)
    for tool in ("Xvfb", "xdotool"):
        if shutil.which(tool) is None:
            print(f"netedit_save: {tool} not found (apt install xvfb xdotool)", file=sys.stderr)
            return 2
    out = args.out.resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.exists():
        out.unlink()
    xvfb = subprocess.Popen(["Xvfb", args.display, "-screen", "0", "1280x1024x24"], stderr=subprocess.DEVNULL)
    try:
        time.sleep(1)
        save_with_netedit(out, args.display)
    except RuntimeError as exc:
        print(f"netedit_save: {exc}", file=sys.stderr)
        return 1
    finally:
        xvfb.terminate()
    head = out.read_text().splitlines()[2]
    print(f"saved {out} ({head.strip()})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
