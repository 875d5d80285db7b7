import numpy as np

from hbc.model import support


def test_hull_drops_interior_points_and_is_counter_clockwise():
    pts = np.array([[0, 0], [2, 0], [2, 1], [0, 1], [1, 0.5], [0.5, 0.2]])
    hull = support.convex_hull(pts)
    assert len(hull) == 4
    assert support.area(hull) == 2.0


def test_contains_and_centroid():
    hull = support.convex_hull(np.array([[0, 0], [2, 0], [2, 1], [0, 1]]))
    assert support.contains(hull, [1, 0.5])
    assert support.contains(hull, [2, 0.5])  # on the edge
    assert not support.contains(hull, [2.01, 0.5])
    assert not support.contains(hull, [1, -0.1])
    np.testing.assert_allclose(support.centroid(hull), [1, 0.5])


def test_triangle_centroid_and_degenerate_polygons():
    tri = support.convex_hull(np.array([[0, 0], [3, 0], [0, 3]]))
    np.testing.assert_allclose(support.centroid(tri), [1, 1])
    line = support.convex_hull(np.array([[0, 0], [1, 0]]))
    assert not support.contains(line, [0.5, 0])  # a line holds no CoM
    np.testing.assert_allclose(support.centroid(line), [0.5, 0])
