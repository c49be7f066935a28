"""Orbit capture through the black box (perfect boxes from the oracle isolate the motion logic)."""

import math

from exploreai.app import make
from exploreai.evaluation.oracle_detector import OracleDetector
from exploreai.exploration.capture import Target, centre_on, orbit_capture
from exploreai.exploration.motion import Driver
from exploreai.oracle import oracle_for
from exploreai.perception import signature
from exploreai.perception.signature import crop


def sink(side, obs, det):
    sig = tuple(float(v) for v in signature(crop(obs.rgb, det.box))) if det else ()
    return f"views/{side}.jpg", f"frames/{side}.jpg", sig


def test_four_views_of_a_free_standing_table():
    with make("world:living-room", width=320, height=180) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        assert driver.go_to(3.5, 4.9, within_m=0.25, phase="far") == "reached"
        table = Target("table", 3.5, 3.8, width_m=1.0, height_m=0.75)
        det = centre_on(driver, detector, table)
        assert det is not None and det.label == "table"
        result = orbit_capture(driver, detector, table, sink)
    confirmed = {v.angle for v in result.views if v.confirmed}
    assert confirmed == {"front", "right", "back", "left"}
    assert all(len(v.signature) == 56 for v in result.views)
    assert {w.phase for w in result.waypoints} == {"orbit", "near"} or {w.phase for w in result.waypoints} == {"orbit"}
    # in the open the walker circles sideways (a turn and a sidestep per 10° position), not by
    # turning away, walking and turning back; the four captures add a few centring inputs each
    positions = 35
    assert len(result.waypoints) <= 2 * positions + 4 * 4, len(result.waypoints)


def test_retracing_an_orbit_cuts_corners_over_known_ground():
    with make("world:living-room", width=320, height=180, depth=True) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        assert driver.go_to(3.5, 4.9, within_m=0.25, phase="far") == "reached"
        table = Target("table", 3.5, 3.8, width_m=1.0, height_m=0.75)
        centre_on(driver, detector, table)
        start = driver.pose.xz
        result = orbit_capture(driver, detector, table, sink)
        before = driver.steps
        driver.retrace([(w.x_m, w.z_m) for w in reversed(result.waypoints)][1:], phase="return")
        back = [w for w in driver.waypoints if w.step > before]
    assert math.dist(driver.pose.xz, start) <= 0.3
    moved = [b for a, b in zip([result.waypoints[-1]] + back, back) if math.dist((a.x_m, a.z_m), (b.x_m, b.z_m)) > 0.01]
    assert moved and all(math.dist((w.x_m, w.z_m), (3.5, 3.8)) > 0.6 for w in back)  # around the table, not through it
    assert len(back) < len(result.waypoints) / 2, (len(back), len(result.waypoints))


def test_a_shelf_against_the_wall_gives_its_reachable_sides():
    with make("world:living-room", width=320, height=180) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        # the bookcase stands against the west wall at (0.3, 1.6), facing east
        assert driver.go_to(1.6, 1.3, within_m=0.25, phase="far") == "reached"
        shelf = Target("shelf", 0.3, 1.6, width_m=1.0, height_m=1.0)
        centre_on(driver, detector, shelf)
        result = orbit_capture(driver, detector, shelf, sink)
    assert result.reached["front"] and not result.reached["back"]  # the wall is behind it
    assert sum(v.confirmed for v in result.views) >= 2
    assert result.blocked_steps > 0


def test_face_bearing_squares_up_to_the_visible_face():
    import math

    from exploreai.app import Action, Pose, make
    from exploreai.evaluation.oracle_detector import OracleDetector
    from exploreai.exploration.capture import face_bearing
    from exploreai.exploration.motion import angle_diff
    from exploreai.oracle import oracle_for

    # the sedan at (14, 9) faces north (yaw 0): its faces' normals point 0, 90, 180, 270
    with make("world:parking", width=320, height=180, depth=True) as app:
        det = OracleDetector(oracle_for(app))
        for bearing in (60.0, 135.0, 200.0, 250.0):  # stand off-axis, look at the car
            b = math.radians(bearing)
            x, z = 14.0 + 6.0 * math.sin(b), 9.0 + 6.0 * math.cos(b)
            app.reset()
            app._pose = Pose(x, 1.6, z, (bearing + 180.0) % 360, -5.0)  # test set-up: stand there
            obs = app.act(Action.turn(0.0))
            car = next(d for d in det.detect(obs) if d.label == "car")
            face = face_bearing(obs, car)
            assert face is not None
            assert min(abs(angle_diff(face, a)) for a in (0, 90, 180, 270)) < 8.0, (bearing, face)
    from dataclasses import replace

    assert face_bearing(replace(obs, depth_m=None), car) is None


def test_a_same_label_object_elsewhere_confirms_nothing():
    """With depth, a detection showing only what lies beyond the target (the next room) confirms nothing."""
    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.exploration.capture import _match
    from exploreai.perception import Detection

    depth = np.full((180, 320), 6.0, np.float32)  # what the box shows is 6 m away
    obs = Observation(rgb=np.zeros((180, 320, 3), np.uint8), pose=Pose(0, 1.6, 0, 0), hfov_deg=90.0, depth_m=depth)
    det = Detection("cabinet", 0.9, (140.0, 70.0, 180.0, 110.0))
    assert _match([det], "cabinet", obs, Target("cabinet", 0.0, 2.0, 0.6)) is None  # target 2 m ahead
    assert _match([det], "cabinet", obs, Target("cabinet", 0.0, 6.2, 0.6)) == det
    nearer = Observation(rgb=obs.rgb, pose=obs.pose, hfov_deg=90.0, depth_m=np.full((180, 320), 1.0, np.float32))
    assert _match([det], "cabinet", nearer, Target("cabinet", 0.0, 3.0, 0.6)) == det  # something in front hides part
    no_depth = Observation(rgb=obs.rgb, pose=obs.pose, hfov_deg=90.0)
    assert _match([det], "cabinet", no_depth, Target("cabinet", 0.0, 2.0, 0.6)) == det
