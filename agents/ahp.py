"""Weights of the evaluation indicators by the Analytic Hierarchy Process (Saaty).

A pairwise-comparison matrix ``A`` (``A[i][j]`` = how much more indicator i matters than
j, ``A[j][i] = 1 / A[i][j]``) gives weights = its principal eigenvector, normalised to
sum 1. Its consistency ratio ``CR = CI / RI`` with ``CI = (lambda_max - n) / (n - 1)``
and Saaty's random index RI; a matrix with CR above 0.1 is refused.

A weights file is YAML or JSON, either ``{"weights": {indicator: w, ...}}`` or
``{"indicators": [...], "matrix": [[...], ...]}``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from sumo_env.errors import ConfigError

#: The indicators of the paper's Table II/III, in order.
INDICATORS = ("collision", "lane_centering", "efficiency", "comfort", "energy")
#: Table II of the paper.
PAPER_WEIGHTS = {"collision": 0.4764, "lane_centering": 0.2853, "efficiency": 0.1428, "comfort": 0.0634, "energy": 0.0320}
#: Saaty's random consistency index by matrix size.
RANDOM_INDEX = {1: 0.0, 2: 0.0, 3: 0.58, 4: 0.90, 5: 1.12, 6: 1.24, 7: 1.32, 8: 1.41, 9: 1.45, 10: 1.49}
MAX_CONSISTENCY_RATIO = 0.1


@dataclass(frozen=True)
class AhpResult:
    weights: dict[str, float]
    lambda_max: float
    consistency_index: float
    consistency_ratio: float


def ahp_weights(matrix: Any, indicators: tuple[str, ...] | list[str] = INDICATORS, source: str = "matrix") -> AhpResult:
    """Weights from a pairwise-comparison matrix; :class:`ConfigError` if it is malformed or inconsistent."""
    a = np.asarray(matrix, dtype=float)
    n = len(indicators)
    if a.shape != (n, n):
        raise ConfigError(f"{source}: the comparison matrix must be {n}x{n} for {list(indicators)}, got shape {a.shape}")
    if np.any(a <= 0) or not np.all(np.isfinite(a)):
        raise ConfigError(f"{source}: comparison matrix entries must be positive and finite")
    if not np.allclose(a * a.T, 1.0, rtol=1e-2):
        raise ConfigError(f"{source}: the comparison matrix must be reciprocal (A[j][i] = 1 / A[i][j])")
    values, vectors = np.linalg.eig(a)
    k = int(np.argmax(values.real))
    lambda_max = float(values[k].real)
    principal = np.abs(vectors[:, k].real)
    weights = principal / principal.sum()
    ci = (lambda_max - n) / (n - 1) if n > 1 else 0.0
    ri = RANDOM_INDEX.get(n, 1.49)
    cr = ci / ri if ri > 0 else 0.0
    if cr > MAX_CONSISTENCY_RATIO:
        raise ConfigError(
            f"{source}: the comparison matrix is inconsistent (consistency ratio {cr:.3f} > {MAX_CONSISTENCY_RATIO}); "
            "revise the judgements"
        )
    return AhpResult(dict(zip(indicators, map(float, weights), strict=True)), lambda_max, ci, cr)


def load_weights(path: str | Path | None) -> tuple[dict[str, float], dict[str, Any]]:
    """(weights, provenance) from a weights file, or the paper's Table II when ``path`` is None."""
    if path is None:
        return dict(PAPER_WEIGHTS), {"source": "paper Table II"}
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ConfigError(f"weights file {path}: cannot be read: {' '.join(str(exc).split())[:200]}") from exc
    if not isinstance(data, dict):
        raise ConfigError(f"weights file {path}: expected a mapping with 'weights' or 'indicators' + 'matrix'")
    if "weights" in data:
        if not isinstance(data["weights"], dict):
            raise ConfigError(f"weights file {path}: 'weights' must map each indicator to a number")
        _check_indicators([str(k) for k in data["weights"]], path)
        weights = {}
        for key, value in data["weights"].items():
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
                raise ConfigError(f"weights file {path}: weight of {key!r} must be a finite number >= 0, got {value!r}")
            weights[str(key)] = float(value)
        total = sum(weights.values())
        if total <= 0:
            raise ConfigError(f"weights file {path}: the weights sum to 0; give at least one positive weight")
        return {k: weights[k] / total for k in INDICATORS}, {"source": str(path)}
    unknown = sorted(set(data) - {"indicators", "matrix"})
    if unknown or "matrix" not in data:
        raise ConfigError(f"weights file {path}: unknown key(s) {unknown} or no 'matrix'; known: weights, indicators, matrix")
    indicators = list(data.get("indicators", INDICATORS))
    _check_indicators(indicators, path)
    result = ahp_weights(data["matrix"], indicators, source=f"weights file {path}")
    return {k: result.weights[k] for k in INDICATORS}, {
        "source": str(path),
        "lambda_max": result.lambda_max,
        "consistency_index": result.consistency_index,
        "consistency_ratio": result.consistency_ratio,
    }


def _check_indicators(names: list[str], path: Path) -> None:
    if sorted(names) != sorted(INDICATORS):
        raise ConfigError(f"weights file {path}: indicators must be exactly {list(INDICATORS)}, got {names}")


def total_score(indicators: dict[str, float], weights: dict[str, float]) -> float:
    """The weighted sum of Table III."""
    return float(sum(weights[k] * indicators[k] for k in INDICATORS))
