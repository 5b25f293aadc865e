import numpy as np
import pytest

from crustmesh.quality import face_quality


def _independent(p):
    """Angles by the law of cosines, radii by Heron's formula."""
    a = np.linalg.norm(p[:, 1] - p[:, 2], axis=1)  # opposite vertex 0
    b = np.linalg.norm(p[:, 2] - p[:, 0], axis=1)
    c = np.linalg.norm(p[:, 0] - p[:, 1], axis=1)
    s = (a + b + c) / 2
    area = np.sqrt(np.maximum(s * (s - a) * (s - b) * (s - c), 0))
    alpha = np.degrees(np.arccos(np.clip((b**2 + c**2 - a**2) / (2 * b * c), -1, 1)))
    beta = np.degrees(np.arccos(np.clip((a**2 + c**2 - b**2) / (2 * a * c), -1, 1)))
    gamma = 180 - alpha - beta
    angles = np.stack([alpha, beta, gamma], 1)
    r_in = area / s
    r_circ = a * b * c / (4 * area)
    longest = np.maximum(np.maximum(a, b), c)
    return angles, longest / (2 * np.sqrt(3) * r_in), 2 * r_in / r_circ, area


def test_equilateral_is_one():
    h = np.sqrt(3) / 2
    v = np.array([[0, 0, 0], [2, 0, 0], [1, 2 * h, 0]], float) + [3, -1, 7]
    q = face_quality(v, [[0, 1, 2]])
    assert q["min_angle_deg"][0] == pytest.approx(60)
    assert q["max_angle_deg"][0] == pytest.approx(60)
    assert q["aspect_ratio"][0] == pytest.approx(1, abs=1e-12)
    assert q["radius_ratio"][0] == pytest.approx(1, abs=1e-12)
    assert q["area"][0] == pytest.approx(np.sqrt(3))
    assert not q["zero_area"][0]


def test_right_isosceles():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    q = face_quality(v, [[0, 1, 2]])
    assert q["min_angle_deg"][0] == pytest.approx(45)
    assert q["max_angle_deg"][0] == pytest.approx(90)
    r_in = 0.5 / ((2 + np.sqrt(2)) / 2)
    assert q["aspect_ratio"][0] == pytest.approx(np.sqrt(2) / (2 * np.sqrt(3) * r_in))
    assert q["radius_ratio"][0] == pytest.approx(2 * r_in / (np.sqrt(2) / 2))


def test_random_triangles_against_heron():
    rng = np.random.default_rng(5)
    v = rng.normal(size=(3000, 3))
    f = np.arange(3000).reshape(-1, 3)
    q = face_quality(v, f)
    angles, aspect, radius_ratio, area = _independent(v[f])
    np.testing.assert_allclose(q["min_angle_deg"], angles.min(1), rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(q["max_angle_deg"], angles.max(1), rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(q["aspect_ratio"], aspect, rtol=1e-7)
    np.testing.assert_allclose(q["radius_ratio"], radius_ratio, rtol=1e-7)
    np.testing.assert_allclose(q["area"], area, rtol=1e-9)
    assert np.all(q["aspect_ratio"] >= 1 - 1e-12) and np.all(q["radius_ratio"] <= 1)


def test_zero_area_faces():
    v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]], float)
    q = face_quality(v, [[0, 1, 2], [0, 0, 3], [0, 1, 3]])
    assert q["zero_area"].tolist() == [True, True, False]
    assert q["max_angle_deg"][0] == pytest.approx(180) and q["min_angle_deg"][0] == 0
    assert np.isnan(q["min_angle_deg"][1]) and np.isnan(q["max_angle_deg"][1])
    assert np.isinf(q["aspect_ratio"][:2]).all() and (q["radius_ratio"][:2] == 0).all()
    assert q["area"][0] == 0


def test_keys_and_shapes():
    q = face_quality(np.eye(3), [[0, 1, 2], [2, 1, 0]])
    assert set(q) == {
        "min_angle_deg",
        "max_angle_deg",
        "aspect_ratio",
        "radius_ratio",
        "area",
        "zero_area",
    }
    assert all(a.shape == (2,) for a in q.values())
    empty = face_quality(np.eye(3), np.empty((0, 3), int))
    assert all(a.shape == (0,) for a in empty.values())


def test_invalid_input():
    with pytest.raises(ValueError, match="vertices must have shape"):
        face_quality(np.zeros((3, 2)), [[0, 1, 2]])
    with pytest.raises(ValueError, match="out of range"):
        face_quality(np.zeros((3, 3)), [[0, 1, 3]])
