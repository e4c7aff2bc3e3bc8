"""Top-down ``rgb_array`` frames drawn from road geometry and vehicle boxes (no display needed).

Backends hand over plain geometry (:class:`~sumo_env.frame.RoadGeometry` once,
:class:`~sumo_env.frame.VehicleBox` lists per image) in world coordinates; this module draws them with Pillow, a few
milliseconds a frame, so every step of an evaluation episode can be recorded. The view
follows the ego; the ego is red, human drivers grey-blue, the ego's target exit green, and
the ego's speed and TTC are written in the corner.
"""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw

from sumo_env.frame import RoadGeometry, VehicleBox

ROAD = (96, 96, 96)
BACKGROUND = (236, 238, 230)
MARKING = (250, 250, 250)
EGO = (214, 40, 40)
HUMAN = (70, 110, 160)
TARGET = (40, 160, 70)
TEXT = (20, 20, 20)


class TopDownRenderer:
    """Draws :class:`RoadGeometry` and vehicles into ``size`` x ``size`` RGB frames."""

    def __init__(self, road: RoadGeometry, size: int = 600, view_radius: float = 60.0):
        self.road = road
        self.size = size
        self.view_radius = view_radius
        self.scale = size / (2.0 * view_radius)  # pixels per metre

    def _to_pixels(self, points: np.ndarray, centre: tuple[float, float]) -> list[tuple[float, float]]:
        px = (points[:, 0] - centre[0]) * self.scale + self.size / 2
        py = self.size / 2 - (points[:, 1] - centre[1]) * self.scale  # image y points down
        return list(zip(px.tolist(), py.tolist(), strict=True))

    def draw(
        self,
        vehicles: list[VehicleBox],
        centre: tuple[float, float],
        target: np.ndarray | None = None,
        text: list[str] | None = None,
    ) -> np.ndarray:
        """One frame centred on ``centre`` (world metres), as a (size, size, 3) uint8 array."""
        image = Image.new("RGB", (self.size, self.size), BACKGROUND)
        draw = ImageDraw.Draw(image)
        reach = self.view_radius * 1.5
        for area in self.road.areas:
            if _near(area, centre, reach + 50.0):
                draw.polygon(self._to_pixels(area, centre), fill=ROAD)
        for line, width in self.road.lanes:
            if _near(line, centre, reach + 200.0):
                draw.line(self._to_pixels(line, centre), fill=ROAD, width=max(1, round(width * self.scale)), joint="curve")
        for line, _width in self.road.lanes:
            if _near(line, centre, reach + 200.0):
                draw.line(self._to_pixels(line, centre), fill=MARKING, width=1)
        if target is not None and len(target) > 1:
            draw.line(self._to_pixels(target, centre), fill=TARGET, width=max(2, round(1.2 * self.scale)), joint="curve")
        for box in sorted(vehicles, key=lambda b: b.ego):
            corners = _corners(box)
            draw.polygon(self._to_pixels(corners, centre), fill=EGO if box.ego else HUMAN, outline=(0, 0, 0))
        if text:
            draw.multiline_text((8, 8), "\n".join(text), fill=TEXT, spacing=2)
        return np.asarray(image, dtype=np.uint8)


def _near(points: np.ndarray, centre: tuple[float, float], reach: float) -> bool:
    d = np.abs(points - np.asarray(centre))
    return bool(np.any((d[:, 0] < reach) & (d[:, 1] < reach)))


def _corners(box: VehicleBox) -> np.ndarray:
    c, s = math.cos(box.heading), math.sin(box.heading)
    hl, hw = box.length / 2, box.width / 2
    local = np.array([(hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw)])
    return np.column_stack((box.x + local[:, 0] * c - local[:, 1] * s, box.y + local[:, 0] * s + local[:, 1] * c))


def overlay_text(image: np.ndarray, lines: list[str]) -> np.ndarray:
    """``lines`` written in the top-left corner of an RGB frame (on a light box, readable on any road)."""
    picture = Image.fromarray(image)
    draw = ImageDraw.Draw(picture)
    box = draw.multiline_textbbox((8, 8), "\n".join(lines), spacing=2)
    draw.rectangle((box[0] - 3, box[1] - 3, box[2] + 3, box[3] + 3), fill=BACKGROUND)
    draw.multiline_text((8, 8), "\n".join(lines), fill=TEXT, spacing=2)
    return np.asarray(picture, dtype=np.uint8)


def info_text(speed: float, ttc: float, time: float) -> list[str]:
    """The corner text: time, speed and TTC."""
    ttc_text = "inf" if math.isinf(ttc) else f"{ttc:.1f} s"
    return [f"t {time:5.1f} s", f"speed {speed:4.1f} m/s", f"TTC {ttc_text}"]
