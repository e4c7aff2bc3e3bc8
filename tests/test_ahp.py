import numpy as np
import pytest

from agents.ahp import INDICATORS, PAPER_WEIGHTS, ahp_weights, load_weights, total_score
from sumo_env.errors import ConfigError


def test_consistent_matrix_gives_back_its_weights():
    w = np.array([0.4764, 0.2853, 0.1428, 0.0634, 0.0320])
    matrix = w[:, None] / w[None, :]  # A[i][j] = w_i / w_j is perfectly consistent
    result = ahp_weights(matrix)
    np.testing.assert_allclose([result.weights[k] for k in INDICATORS], w / w.sum(), atol=1e-9)
    assert result.lambda_max == pytest.approx(5.0)
    assert result.consistency_ratio == pytest.approx(0.0, abs=1e-9)


def test_inconsistent_matrix_is_refused_with_its_ratio():
    matrix = np.ones((5, 5))
    matrix[0, 1], matrix[1, 0] = 9.0, 1 / 9.0  # collision >> lane-centering
    matrix[1, 2], matrix[2, 1] = 9.0, 1 / 9.0  # lane-centering >> efficiency
    matrix[0, 2], matrix[2, 0] = 1 / 9.0, 9.0  # ... yet efficiency >> collision
    with pytest.raises(ConfigError, match=r"inconsistent \(consistency ratio \d\.\d+ > 0.1\)"):
        ahp_weights(matrix)


def test_slightly_inconsistent_matrix_is_accepted_and_ratio_reported():
    # Saaty's scale, close to consistent
    matrix = np.array(
        [
            [1, 2, 3, 7, 9],
            [1 / 2, 1, 2, 5, 8],
            [1 / 3, 1 / 2, 1, 3, 5],
            [1 / 7, 1 / 5, 1 / 3, 1, 2],
            [1 / 9, 1 / 8, 1 / 5, 1 / 2, 1],
        ]
    )
    result = ahp_weights(matrix)
    assert 0 < result.consistency_ratio <= 0.1
    assert sum(result.weights.values()) == pytest.approx(1.0)
    assert max(result.weights, key=result.weights.get) == "collision"


@pytest.mark.parametrize(
    "matrix, match",
    [(np.ones((4, 4)), "5x5"), (-np.ones((5, 5)), "positive"), (np.full((5, 5), 2.0), "reciprocal")],
)
def test_malformed_matrices(matrix, match):
    with pytest.raises(ConfigError, match=match):
        ahp_weights(matrix)


def test_paper_table_iii_totals_from_components():
    """Table III's totals are the plain weighted sums of its columns with Table II's weights."""
    table = {
        "DDPG": ((0.43, 0.8653, 0.8872, 0.8846, 0.8058), 0.6606),
        "PPO": ((0.68, 0.8385, 0.8784, 0.9836, 0.8103), 0.7769),
        "TRPO": ((0.73, 0.9322, 0.9295, 0.8627, 0.7995), 0.8267),
    }
    for components, total in table.values():
        # DDPG's printed total is 3e-4 above its own weighted sum (0.6603): a rounding slip in the paper
        assert total_score(dict(zip(INDICATORS, components, strict=True)), PAPER_WEIGHTS) == pytest.approx(total, abs=5e-4)


def test_weights_files(tmp_path):
    weights, source = load_weights(None)
    assert weights == PAPER_WEIGHTS and "paper" in source["source"]
    direct = tmp_path / "w.yml"
    direct.write_text("weights: {collision: 2, lane_centering: 1, efficiency: 1, comfort: 0.5, energy: 0.5}\n")
    assert load_weights(direct)[0]["collision"] == pytest.approx(0.4)
    w = np.array([5.0, 3.0, 1.0, 1.0, 0.5])
    matrix_file = tmp_path / "m.yml"
    matrix_file.write_text("matrix: " + str((w[:, None] / w[None, :]).tolist()) + "\n")
    weights, source = load_weights(matrix_file)
    assert weights["collision"] == pytest.approx(5 / 10.5) and source["consistency_ratio"] == pytest.approx(0, abs=1e-9)
    bad = tmp_path / "bad.yml"
    bad.write_text("weights: {collision: 1}\n")
    with pytest.raises(ConfigError, match="indicators must be exactly"):
        load_weights(bad)


def test_a_matrix_written_with_rounded_reciprocals_is_accepted():
    # judgements as people write them: 1/3 as 0.33 (1% off), which the reciprocity check tolerates
    result = ahp_weights([[1, 3], [0.33, 1]], indicators=("a", "b"))
    assert result.weights["a"] == pytest.approx(0.75, abs=0.01)
    with pytest.raises(ConfigError, match="reciprocal"):
        ahp_weights([[1, 3], [0.25, 1]], indicators=("a", "b"))
