"""The CPU renderer: image content, depth geometry, instance ids."""

import numpy as np
import pytest

from exploreai.app import Pose
from exploreai.oracle import WorldOracle
from exploreai.world.app import WorldApp
from exploreai.world.render import Renderer


def test_frame_shape_and_content(bar_world):
    r = Renderer(bar_world.geometry, 320, 180)
    res = r.render(Pose(4.75, 1.6, 0.6, 0.0))
    assert res.rgb.shape == (180, 320, 3) and res.rgb.dtype == np.uint8
    assert res.depth_m is None and res.instance_ids is None
    assert res.rgb.std() > 15  # not a flat image
    other = r.render(Pose(4.75, 1.6, 0.6, 180.0)).rgb
    assert np.abs(other.astype(int) - res.rgb).mean() > 10


def test_planar_depth_to_a_wall(bar_world):
    # from (12, 5) facing east, the inner face of the east wall is at x = 14 - 0.075
    r = Renderer(bar_world.geometry, 161, 91)
    res = r.render(Pose(12.0, 1.6, 5.0, 90.0), depth=True)
    assert res.depth_m[45, 80] == pytest.approx(1.925, abs=0.01)
    # planar depth is constant across a wall seen head-on
    assert res.depth_m[45, 20] == pytest.approx(1.925, abs=0.01)


def test_instance_ids_name_the_object_in_view(bar_world):
    oracle = WorldOracle(bar_world, 161, 91)
    counter = next(o for o in oracle.objects() if o.id == "counter")
    ids = oracle.instance_ids(Pose(7.0, 1.2, 5.6, 0.0, -15.0))  # in front of the counter, looking at it
    assert ids[60, 80] == counter.instance_id
    assert {o.instance_id for o in oracle.objects()} >= set(np.unique(ids)) - {0}


def test_up_to_720p_and_depth_option():
    with WorldApp("road", width=1280, height=720, depth=True) as app:
        obs = app.reset()
        assert obs.rgb.shape == (720, 1280, 3)
        assert obs.depth_m.shape == (720, 1280)
        assert np.isinf(obs.depth_m[0, 640])  # sky
        assert app.info.has_depth
    with pytest.raises(Exception, match="1280x720"):
        WorldApp("road", width=1920, height=1080)


def test_oracle_mesh_matches_placement(bar_world):
    oracle = WorldOracle(bar_world)
    verts, tris = oracle.mesh("table_1")
    table = next(o for o in oracle.objects() if o.id == "table_1")
    assert verts[:, 0].mean() == pytest.approx(table.position[0], abs=0.05)
    assert tris.max() < len(verts)


def _agreement_poses(world):
    """Spawn and the middle of the scene, four headings, level and tilted; one pose a hand's
    width from a wall, so triangles reach behind the camera and must be clipped."""
    x0, z0, x1, z1 = world.spec.bounds
    sx, sz, _ = world.spec.spawn
    spots = [(sx, sz)] + [(x0 + f * (x1 - x0), z0 + f * (z1 - z0)) for f in (0.35, 0.5, 0.65)]
    spots = [s for s in spots if world.grid.is_free(*s)]
    poses = [Pose(x, world.spec.eye_height_m, z, yaw, pitch)
             for x, z in spots for yaw in (0.0, 90.0, 180.0, 270.0) for pitch in (0.0, -30.0)]
    poses.append(Pose(x0 + 0.1, world.spec.eye_height_m, (z0 + z1) / 2, 280.0, 10.0))
    return poses


@pytest.mark.parametrize("scene", ["bar", "cabin", "living-room", "road", "city", "parking"])
def test_rasteriser_agrees_with_embree(scene):
    from exploreai.world.app import load_world

    world = load_world(scene)
    fast = Renderer(world.geometry, 320, 180)
    ref = Renderer(world.geometry, 320, 180, backend="embree")
    n = differ_depth = differ_ids = differ_rgb = 0
    for pose in _agreement_poses(world):
        a = fast.render(pose, depth=True, instances=True)
        b = ref.render(pose, depth=True, instances=True)
        # the same pixels see something (no cracks, nothing behind the camera) ...
        assert np.array_equal(np.isfinite(a.depth_m), np.isfinite(b.depth_m)), pose
        hit = np.isfinite(b.depth_m)
        # ... at the same planar depth, but for pixel centres on an edge, which either side may take
        differ_depth += int((np.abs(a.depth_m[hit] - b.depth_m[hit]) > 1e-4 * b.depth_m[hit] + 1e-5).sum())
        differ_ids += int((a.instance_ids != b.instance_ids).sum())
        # a texel boundary may fall the other way for a depth a few ulps off
        differ_rgb += int((np.abs(a.rgb.astype(int) - b.rgb).max(axis=2) > 8).sum())
        n += a.depth_m.size
    assert differ_depth / n < 1e-5 and differ_ids / n < 1e-5 and differ_rgb / n < 1e-3


def test_unknown_backend_is_refused(bar_world):
    from exploreai.errors import AppError

    with pytest.raises(AppError, match="backend.*'gpu'"):
        Renderer(bar_world.geometry, backend="gpu")
