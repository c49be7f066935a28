"""Centring and orbit capture through the black box (perfect boxes from the oracle isolate the motion logic)."""

import math

import pytest

from exploreai.app import make
from exploreai.errors import ConfigError
from exploreai.evaluation.oracle_detector import OracleDetector
from exploreai.exploration.centre import Target, centre_on
from exploreai.exploration.motion import Driver
from exploreai.exploration.orbit import _next_position, orbit_capture, orbit_stride
from exploreai.exploration.views import to_view
from exploreai.oracle import oracle_for
from exploreai.sides import CLOCKWISE, DIAGONAL_OFFSET_DEG


def orbit_the_table(stride_deg):
    with make("world:living-room", width=320, height=180) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        assert driver.go_to(3.5, 4.9, within_m=0.25, phase="far") == "reached"
        table = Target("table", 3.5, 3.8, width_m=1.0, height_m=0.75)
        det = centre_on(driver, detector, table)
        assert det is not None and det.label == "table"
        return orbit_capture(driver, detector, table, stride_deg=stride_deg)


def test_four_views_of_a_free_standing_table():
    paper, strided = orbit_the_table(10.0), orbit_the_table(None)
    for result in (paper, strided):
        confirmed = {s.side for s in result.shots if s.confirmed}
        # the four sides, and the half-way views the orbit's frames give (views.faceless_views)
        assert confirmed & set(CLOCKWISE) == {"front", "right", "back", "left"}
        assert confirmed - set(CLOCKWISE) <= set(DIAGONAL_OFFSET_DEG)
        assert all(len(to_view(s).signature) == 56 for s in result.shots)
        assert {w.phase for w in result.waypoints} == {"orbit"}  # in the open: no near-view walk to square up
    # in the open the walker circles sideways (a turn and a sidestep per position), not by
    # turning away, walking and turning back; the four captures add a few centring inputs each.
    # The paper's orbit walks 31 positions beyond where it stood: to the left side at 270°, and
    # on to 310°, the front-left's frame (a front squared up to a face may be 45° off the table's)
    assert len(paper.frames) == 32
    assert len(paper.waypoints) <= 2 * 31 + 4 * 4 + 8, len(paper.waypoints)  # 8: refused steps round chairs
    # striding 30° on this 1.25 m circle it walks 11 (to 330°, past the front-left), and 10° at a
    # time over the three arcs where the table's chairs refused a stride (6 more positions); each
    # refused sidestep costs 2 inputs
    assert len(strided.frames) == 18
    assert len(strided.waypoints) <= 64 < len(paper.waypoints), (len(strided.waypoints), len(paper.waypoints))


def test_the_orbit_strides_as_far_as_one_sidestep_keeps_the_target_in_view():
    # 30° divides the 90° between sides and turns the sidestep 15° off square at either end;
    # 40° does not divide 90°, 90° would turn it 45°. A chord over 2 m is walked instead: the stride shrinks
    assert orbit_stride(10.0, 1.4) == 30.0
    assert orbit_stride(10.0, 3.8) == 30.0
    assert orbit_stride(10.0, 4.0) == 10.0  # 2 * 4.0 * sin 15° = 2.07 m
    assert orbit_stride(15.0, 1.0) == 45.0  # a 24-position circle: 45° is 22.5° off square
    assert orbit_stride(90.0, 1.0) == 90.0  # nothing finer to take
    assert [_next_position(a, 30.0, 1) for a in (0.0, 3.2, 29.9, 29.9999999, 30.0)] == [30.0, 30.0, 30.0, 60.0, 60.0]
    assert [_next_position(a, 30.0, -1) for a in (0.0, -3.2, 30.0)] == [-30.0, -30.0, 0.0]


def test_orbit_steps_must_put_the_sides_on_the_circle():
    with pytest.raises(ConfigError, match="multiple of 4"):
        orbit_capture(None, None, Target("table", 0, 0), steps=30)


def test_retracing_an_orbit_cuts_corners_over_known_ground():
    with make("world:living-room", width=320, height=180, depth=True) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        assert driver.go_to(3.5, 4.9, within_m=0.25, phase="far") == "reached"
        table = Target("table", 3.5, 3.8, width_m=1.0, height_m=0.75)
        centre_on(driver, detector, table)
        start = driver.pose.xz
        result = orbit_capture(driver, detector, table, stride_deg=10.0)  # every 10°: the paper's orbit
        before = driver.steps
        driver.retrace([(w.x_m, w.z_m) for w in reversed(result.waypoints)][1:], phase="return")
        back = [w for w in driver.waypoints if w.step > before]
    assert math.dist(driver.pose.xz, start) <= 0.3
    moved = [b for a, b in zip([result.waypoints[-1]] + back, back) if math.dist((a.x_m, a.z_m), (b.x_m, b.z_m)) > 0.01]
    assert moved and all(math.dist((w.x_m, w.z_m), (3.5, 3.8)) > 0.6 for w in back)  # around the table, not through it
    assert len(back) < len(result.waypoints) / 2, (len(back), len(result.waypoints))


def orbit_the_bookcase(**kw):
    with make("world:living-room", width=320, height=180) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        # the bookcase stands against the west wall at (0.3, 1.6), facing east
        assert driver.go_to(1.6, 1.3, within_m=0.25, phase="far") == "reached"
        shelf = Target("shelf", 0.3, 1.6, width_m=1.0, height_m=1.0)
        centre_on(driver, detector, shelf)
        return orbit_capture(driver, detector, shelf, **kw)


def test_a_shelf_against_the_wall_gives_its_reachable_sides():
    result = orbit_the_bookcase()
    assert result.reached == {"front": True, "right": True, "back": False, "left": True}  # the wall is behind it
    assert {s.side for s in result.shots if s.confirmed} & set(CLOCKWISE) == {"front", "right", "left"}
    assert result.blocked_steps > 0


def test_face_bearing_squares_up_to_the_visible_face():
    import math

    from exploreai.app import Action, Pose, make
    from exploreai.evaluation.oracle_detector import OracleDetector
    from exploreai.exploration.face import face_bearing
    from exploreai.sides import angle_diff
    from exploreai.oracle import oracle_for

    # the sedan at (14, 9) faces north (yaw 0): its faces' normals point 0, 90, 180, 270
    with make("world:parking", width=320, height=180, depth=True) as app:
        det = OracleDetector(oracle_for(app))
        for bearing in (60.0, 135.0, 200.0, 250.0):  # stand off-axis, look at the car
            b = math.radians(bearing)
            x, z = 14.0 + 6.0 * math.sin(b), 9.0 + 6.0 * math.cos(b)
            obs = app.place(Pose(x, 1.6, z, (bearing + 180.0) % 360, -5.0))  # test set-up: stand there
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
    from exploreai.exploration.centre import match_target as _match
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


def test_match_target_prefers_the_box_at_the_targets_range_over_one_further_off_nearer_the_centre():
    """Bar's tables: orbiting one, the camera sees it low in the frame (its near edge 1.2 m off)
    and the next table 3 m off near the image centre. Both pass the "not beyond" check; the one
    at the target's range is the target."""
    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.exploration.centre import match_target as _match
    from exploreai.perception import Detection

    depth = np.full((360, 640), 9.0, np.float32)
    depth[216:360, 195:456] = 1.2  # the target's near edge, at the frame's bottom
    depth[146:213, 275:358] = 2.95  # the next table, further off, near the centre
    obs = Observation(rgb=np.zeros((360, 640, 3), np.uint8), pose=Pose(0, 1.6, 0, 0, -15.0), hfov_deg=90.0,
                      depth_m=depth)
    near, far = Detection("table", 0.9, (195.0, 216.0, 456.0, 360.0)), Detection("table", 0.7, (275.0, 146.0, 358.0, 213.0))
    target = Target("table", 0.0, 1.75, 1.0, 0.38)
    assert _match([near, far], "table", obs, target) == near
    assert _match([far], "table", obs, target) == far  # alone, it is still not beyond the target: kept as before
    # two boxes both at the target's range (bottles side by side): the one nearer the centre
    depth[:] = 1.7
    left, centre = Detection("table", 0.9, (100.0, 150.0, 200.0, 250.0)), Detection("table", 0.9, (280.0, 150.0, 360.0, 250.0))
    assert _match([left, centre], "table", obs, target) == centre


def test_match_target_prefers_the_box_whose_middle_is_at_the_targets_range():
    """Room 80007's chair: orbiting it 1.5 m off, the camera sees it at the frame's bottom and a
    chair 3.9 m off near the centre, whose box's lower rows take in the near chair's seat. Both
    boxes' nearest depth is then at the target's range; only the near one's middle is."""
    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.exploration.centre import match_target as _match
    from exploreai.perception import Detection

    depth = np.full((360, 640), 9.0, np.float32)
    depth[146:191, 300:342] = 3.9  # the far chair
    depth[191:360, 226:348] = 1.3  # the near chair's seat and legs, into the far box's lower rows
    obs = Observation(rgb=np.zeros((360, 640, 3), np.uint8), pose=Pose(0, 1.6, 0, 0, 0.0), hfov_deg=90.0,
                      depth_m=depth)
    near, far = Detection("chair", 0.6, (226.0, 191.0, 348.0, 360.0)), Detection("chair", 0.8, (300.0, 140.0, 342.0, 213.0))
    target = Target("chair", 0.0, 1.5, 0.5, 0.45)
    assert _match([near, far], "chair", obs, target) == near
    assert _match([far], "chair", obs, target) == far  # alone it is kept, as before (a sign's pole)


def test_match_target_takes_the_box_where_the_estimate_projects_not_one_nearer_the_centre():
    """Café 80050's glasses on a counter: the camera's turn left the target (its estimate within
    0.01 m of it) at the frame's left, column 61, and another glass at the counter's far end sat
    near the image centre. That glass is not the target; with the target's own box in the frame
    too, the target's is taken; with only the other one's, nothing is (no view is confirmed)."""
    import math

    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.exploration.centre import match_target as _match
    from exploreai.perception import Detection

    obs = Observation(rgb=np.zeros((360, 640, 3), np.uint8), pose=Pose(0, 1.6, 0, 0, 0.0), hfov_deg=90.0,
                      depth_m=np.full((360, 640), 1.6, np.float32))
    # 1.6 m ahead and 1.2 m to the left: column 320 - 320 * 1.2 / 1.6 = 80
    glass = Target("glass", -1.2, 1.6, 0.3, 1.1)
    other = Detection("glass", 0.8, (307.0, 141.0, 320.0, 173.0))
    mine = Detection("glass", 0.6, (70.0, 150.0, 88.0, 182.0))
    assert _match([other, mine], "glass", obs, glass) == mine
    assert _match([other], "glass", obs, glass) is None
    # within the slack (0.3 m at 1.6 m: 60 px) of the column, the box is the target's, seen from
    # an estimate a little off
    near = Detection("glass", 0.8, (130.0, 150.0, 140.0, 182.0))
    assert _match([near], "glass", obs, glass) == near
    # a box cut by the frame's side reaches on beyond it: a car beside the camera, its centre out of view
    car = Target("car", -3.0, 1.0, 1.8, 0.7)
    assert math.degrees(math.atan2(3.0, 1.0)) > 45  # out of the 90° frame
    cut = Detection("car", 0.8, (0.0, 60.0, 200.0, 300.0))
    assert _match([cut], "car", obs, car) == cut
    # without a target, the box nearest the centre, as before
    assert _match([other, mine], "glass", obs) == other


def test_a_box_too_short_for_the_target_at_its_range_is_something_further_off():
    """Garage 80031: the orbit stood 0.4 m off a car's side; the car filled the frame unboxed and the
    detector boxed the car beyond, over its roof (51 px high: 0.3 m at the target's range, where a
    car is 1.4 m). That box is not the target, with depth or without; a whole box of the target's
    height is, and so is a box cut by the frame's bottom (its height is not measured)."""
    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.exploration.centre import match_target as _match
    from exploreai.perception import Detection

    depth = np.full((360, 640), 9.0, np.float32)
    depth[200:360, :] = 1.2  # the target's roof and side, filling the frame's lower part
    obs = Observation(rgb=np.zeros((360, 640, 3), np.uint8), pose=Pose(0, 1.6, 0, 0, 0.0), hfov_deg=90.0,
                      depth_m=depth)
    car = Target("car", 0.0, 2.0, 1.8, 0.7)
    beyond = Detection("car", 0.8, (248.0, 162.0, 401.0, 213.0))
    assert _match([beyond], "car", obs, car) is None
    assert _match([beyond], "car", Observation(rgb=obs.rgb, pose=obs.pose, hfov_deg=90.0), car) is None
    whole = Detection("car", 0.8, (100.0, 40.0, 540.0, 300.0))  # 260 px: 1.6 m at 2 m
    assert _match([beyond, whole], "car", obs, car) == whole
    cut = Detection("car", 0.8, (0.0, 300.0, 640.0, 360.0))
    assert _match([cut], "car", obs, car) == cut
    far_off = Target("car", 0.0, 9.0, 1.8, 0.7)  # the same box is the target when it stands 9 m off
    assert _match([beyond], "car", obs, far_off) == beyond


def test_square_axis_finds_an_l_of_two_faces_and_nothing_on_a_round_object():
    """A car seen at its corner shows two faces at right angles; a round bin shows no direction."""
    import numpy as np

    from exploreai.exploration.face import square_axis
    from exploreai.sides import angle_diff

    rng = np.random.default_rng(0)
    for yaw in (0.0, 30.0, 62.0):
        b = math.radians(yaw)
        along, across = np.array([math.sin(b), math.cos(b)]), np.array([math.cos(b), -math.sin(b)])
        side = [t * along for t in np.linspace(0.0, 2.0, 60)]  # 2 m of one face, 1 m of the other
        end = [t * across for t in np.linspace(0.0, 1.0, 30)]
        pts = np.array(side + end) + rng.normal(0.0, 0.01, (90, 2)) + np.array([5.0, 3.0])
        got = square_axis(pts)
        assert got is not None and min(abs(angle_diff(got, yaw + 90 * k)) for k in range(4)) < 3.0, (yaw, got)
    a = np.linspace(0, math.pi, 80)  # the visible half of a 0.3 m bin
    arc = np.c_[0.3 * np.cos(a), 0.3 * np.sin(a)] + rng.normal(0.0, 0.005, (80, 2))
    assert square_axis(arc) is None


def test_the_corner_fit_ignores_points_lined_up_along_the_line_of_sight():
    """City's stone bench (yaw 180) seen from 40° off its back, as a YOLO run's orbit began: the
    points each pixel column measures through its slats and backrest line up along the camera's
    ray, and the fit without the line of sight squares the bench 50° off; with it, no corner
    answer (the orbit then takes the scene's axes, which are right)."""
    from exploreai.app import Action, Pose
    from exploreai.exploration.face import face_bearing, square_axis, surface_points

    with make("world:city", width=320, height=180, depth=True) as app:
        detector = OracleDetector(oracle_for(app))
        obs = app.place(Pose(24.55, 1.6, 28.15, 140.0, -22.0))  # test set-up: where the run stood
        bench = next(d for d in detector.detect(obs) if d.label == "bench")
    assert square_axis(surface_points(obs, bench)) == 50.0  # the ray's bearing (mod 90), not the bench's
    assert face_bearing(obs, bench, corner=True) is None  # no corner answer: the orbit takes the scene's axes

def test_the_orbit_centre_moves_to_where_the_box_rays_cross():
    """The scans' estimate is off by 0.4 m; three views' box centres pull the circle onto the object."""
    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.exploration.orbit import _Centre
    from exploreai.perception import Detection

    truth = (2.0, 5.0)
    centre = _Centre(Target("car", 2.4, 5.0, width_m=1.8))
    w, h = 320, 180
    for bearing in (0.0, 40.0, 80.0):  # camera 4 m out on that bearing, looking at the truth
        b = math.radians(bearing)
        x, z = truth[0] + 4 * math.sin(b), truth[1] + 4 * math.cos(b)
        yaw = math.degrees(math.atan2(truth[0] - x, truth[1] - z)) % 360
        obs = Observation(rgb=np.zeros((h, w, 3), np.uint8), pose=Pose(x, 1.6, z, yaw), hfov_deg=90.0)
        centre.add(obs, Detection("car", 0.9, (140.0, 80.0, 180.0, 100.0)))  # the box straight ahead
    assert math.dist((centre.target.x_m, centre.target.z_m), truth) < 0.05
    far = _Centre(Target("car", 4.0, 5.0, width_m=1.8))  # 2 m out: a neighbour's boxes, not trusted
    for obs_pose in ((2.0, 9.0), (4.57, 8.06), (5.94, 5.69)):
        x, z = obs_pose
        yaw = math.degrees(math.atan2(truth[0] - x, truth[1] - z)) % 360
        obs = Observation(rgb=np.zeros((h, w, 3), np.uint8), pose=Pose(x, 1.6, z, yaw), hfov_deg=90.0)
        far.add(obs, Detection("car", 0.9, (140.0, 80.0, 180.0, 100.0)))
    assert (far.target.x_m, far.target.z_m) == (4.0, 5.0)


def _frame(bearing, box=(70.0, 30.0, 90.0, 60.0)):
    """A frame 2 m out on ``bearing`` from the origin, looking at it, with the target's box."""
    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.perception import Detection

    b = math.radians(bearing)
    pose = Pose(2 * math.sin(b), 1.6, 2 * math.cos(b), (bearing + 180.0) % 360)
    obs = Observation(rgb=np.zeros((90, 160, 3), np.uint8), pose=pose, hfov_deg=90.0)
    return obs, [Detection("chair", 0.8, box)]


def _shot(side, yaw, step=1, det=True):
    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.exploration.views import Shot
    from exploreai.perception import Detection

    obs = Observation(rgb=np.zeros((90, 160, 3), np.uint8), pose=Pose(0.0, 1.6, 0.0, yaw), hfov_deg=90.0)
    return Shot(side, obs, Detection("chair", 0.9, (70.0, 30.0, 90.0, 60.0)) if det else None, step)


def test_a_side_never_confirmed_takes_the_orbit_frame_nearest_its_bearing():
    from exploreai.exploration.views import CaptureResult, fill_from_frames

    target = Target("chair", 0.0, 0.0, width_m=0.5)
    # front captured but not confirmed; right confirmed; back never reached
    shots = (_shot("front", 180.0, det=False), _shot("right", 270.0, 2))
    result = CaptureResult(shots=shots, taken=shots, axis_deg=0.0, frames=tuple(_frame(b) for b in (8.0, 40.0, 95.0, 150.0)))
    filled = fill_from_frames(result, "chair", target, ("front", "right", "back"), 9)
    views = {s.side: s for s in filled.shots}
    assert views["front"].confirmed and abs(views["front"].yaw_deg - 188.0) < 1e-6  # the frame 8° off
    assert views["front"].step == 9
    assert views["right"].yaw_deg == 270.0  # a confirmed view is kept
    assert "back" not in views  # no frame within 25° of the back
    assert [s.side for s in filled.taken] == ["front", "right", "front"] and filled.reached["front"]
    assert result.shots == shots  # the records are frozen: the fill returned a new result


def test_a_view_is_labelled_with_the_side_its_camera_heading_shows():
    from exploreai.exploration.views import CaptureResult, label_by_heading

    # the front faces east: its camera looks west (heading 270)
    result = CaptureResult(shots=(_shot("front", 290.0),  # 20° off: still the front
                                  _shot("right", 300.0),  # taken for the right, 60° off: shows the front
                                  _shot("back", 135.0)),  # taken for the back, 45° off: still the back
                           axis_deg=90.0)
    assert [s.side for s in label_by_heading(result).shots] == ["front", "front", "back"]
    result = CaptureResult(shots=(_shot("back", 90.0),), axis_deg=0.0)  # looking east: stands west of it
    assert label_by_heading(result).shots[0].side == "left"


def test_a_view_is_named_again_by_where_its_camera_stood_seen_from_the_traces_estimate():
    """A table's orbit circled a centre 1 m off the table (its depth taken on the chair before
    it): the frames it took for the sides stood elsewhere round the table itself. Seen from the
    trace's estimate, where the views' box rays crossed, each view is named by the side its stand
    faces; a view within 45° of its side's bearing (22.5° for a half-way view) keeps its name."""
    from exploreai.evaluation.audit import _side_of
    from exploreai.evaluation.manifest import ManifestTarget
    from exploreai.exploration.views import label_by_stand

    sides = {"front": 0.0, "right": 90.0, "back": 180.0, "left": 270.0, "back-left": 225.0}
    result = _round_orbit((), sides, r=1.25)  # the orbit's centre: the origin
    assert label_by_stand(result.shots, 0.0, (0.0, 0.0)) == result.shots  # no change where it was right
    table = (0.6, 0.8)  # the table itself
    named = label_by_stand(result.shots, 0.0, table)
    assert [s.side for s in named] == ["left", "back", "back", "left", "back-left"]
    # the audit's ±45° rule, for the table squared to the same axis, counts the views the same way
    t = ManifestTarget("table_1", "table", "floor", (table[0], 0.0, table[1]), (1.0, 0.75, 1.0),
                       ("front", "right", "back", "left"), 4, "free-standing", yaw_deg=0.0)
    assert [_side_of(t, (s.obs.pose.x_m, 0.0, s.obs.pose.z_m)) for s in named[:4]] == [s.side for s in named[:4]]


def test_the_capture_policy_decides_what_a_blocked_orbit_does():
    from exploreai.brain import OrbitDecision

    asked = []

    def fixed(captured, missing, within_reach, first_way):  # the multiview ablation's fixed orbit
        asked.append((captured, missing, within_reach, first_way))
        return OrbitDecision((), False, "fixed")

    from exploreai.brain import RulesBrain

    rules = RulesBrain()
    default = orbit_the_bookcase()
    reasoned = orbit_the_bookcase(when_blocked=lambda *a: rules.when_blocked("shelf", *a))
    blind = orbit_the_bookcase(when_blocked=fixed)
    # the rules brain decides what the orbit's default does (the engine passes the brain's hook)
    assert [(s.side, s.yaw_deg) for s in reasoned.shots] == [(s.side, s.yaw_deg) for s in default.shots]
    assert [(w.x_m, w.z_m) for w in reasoned.waypoints] == [(w.x_m, w.z_m) for w in default.waypoints]
    # the bookcase stands against the west wall: the orbit is blocked one way round, turns back,
    # and is blocked the other way round too
    assert len(reasoned.decisions) == 2 and "other way round" in reasoned.decisions[0]
    assert len(asked) == 1 and asked[0][3]  # the fixed orbit stopped at its first block
    got = lambda r: {s.side for s in r.shots if s.confirmed} & set(CLOCKWISE)
    # turning back (and capturing at an angle where blocked) gets a side the fixed orbit never reaches
    assert got(blind) == {"front", "right"} and got(reasoned) == {"front", "right", "left"}


def test_an_angled_armchair_is_squared_up_again_from_the_whole_orbit():
    # cabin's armchair at (5, 1) is turned 315° into its corner; seen from (4.2, 1.9) its first
    # frame shows no clear face, and the orbit starts on the room's axes
    with make("world:cabin", width=320, height=180, depth=True) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        assert driver.go_to(4.2, 1.9, within_m=0.2, phase="far") == "reached"
        chair = Target("chair", 5.0, 1.0, width_m=0.6, height_m=0.9)
        assert centre_on(driver, detector, chair) is not None
        result = orbit_capture(driver, detector, chair)
    off_axes = abs((result.axis_deg - 45.0) % 90.0 - 45.0)  # 0 when squared to the room
    assert off_axes > 37.0, result.axis_deg
    assert any("squared up again" in d for d in result.decisions)


def test_centring_out_of_steps_returns_the_box_the_frame_now_shows():
    from exploreai.exploration.centre import match_target

    with make("world:living-room", width=320, height=180) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        assert driver.go_to(3.5, 4.9, within_m=0.25, phase="far") == "reached"
        table = Target("table", 3.6, 3.8, width_m=1.0, height_m=0.75)  # 0.1 m off: a turn is needed
        det = centre_on(driver, detector, table, tolerance_px=0.0, max_steps=1)  # one turn, then out of steps
        now = match_target(detector.detect(driver.obs), "table", driver.obs, table)
    assert det is not None and det.box == now.box  # not the box from before the last turn


def test_a_step_the_map_has_seen_blocked_is_refused_without_an_input():
    from exploreai.exploration.mapping import BLOCKED
    from exploreai.exploration.orbit import step_to

    with make("world:living-room", width=96, height=54) as app:
        driver = Driver.start(app)
        table = Target("table", driver.pose.x_m, driver.pose.z_m + 1.5, width_m=1.0)
        theta = 200.0  # a point 1.5 m from the table, 0.5 m or so from where the walker stands
        a = math.radians(theta)
        there = (table.x_m + 1.5 * math.sin(a), table.z_m + 1.5 * math.cos(a))
        driver.map.grid[driver.map.cell(*there)] = BLOCKED  # seen in depth there
        before = driver.steps
        assert step_to(driver, table, theta, 1.5) is False
        assert driver.steps == before  # no input spent finding out
        driver.map.bumped[driver.map.cell(*there)] = True  # only a bump's strip marked it: not proof
        assert step_to(driver, table, theta, 1.5) is True and driver.steps > before


class _Refusing:
    """An orbit's stand-in that refuses every stride longer than the grid, as a row of chairs would."""

    def __init__(self):
        from exploreai.exploration.orbit import _Orbit

        self.orbit = _Orbit.__new__(_Orbit)
        self.orbit.grid, self.orbit.stride_cap, self.orbit.wanted = 10.0, None, ("front", "right", "back", "left")
        self.orbit.done, self.orbit.oblique, self.orbit.reached, self.orbit.shots = {"front"}, set(), {}, []
        self.orbit.unsided, self.orbit.flat_from, self.orbit.start_flat, self.orbit.half_way = "", [], None, False
        self.orbit.centre = type("C", (), {"target": Target("table", 0.0, 0.0)})()
        self.visited: list[float] = []
        self.at = 0.0
        self.orbit.step = self.step
        self.orbit.look = lambda: None
        self.orbit.capture = lambda side: self.orbit.done.add(side)

    def step(self, target, theta, r):
        from exploreai.sides import angle_diff

        if abs(angle_diff(self.at, theta)) > 10.0 + 1e-6:
            return False
        self.at = theta
        self.visited.append(theta)
        return True


@pytest.mark.parametrize("rel0, direction", [(0.0, 1.0), (20.0, -1.0), (3.0, 1.0)])
def test_where_every_stride_is_refused_the_orbit_still_goes_round_one_position_at_a_time(rel0, direction):
    # each refused stride costs a pass of the loop but no position: the orbit still reaches every
    # side, where a loop bounded by the circle's 36 positions stopped short of the last one
    stub = _Refusing()
    stub.at = rel0
    assert stub.orbit.go_round(direction, 0.0, rel0, rel0, 1.2, 36) is True
    assert stub.orbit.done == {"front", "right", "back", "left"}
    assert all(round(t) % 10 == 0 for t in stub.visited)  # on the grid all the way round


def test_flatness_tells_a_picture_turned_to_the_camera_from_a_receding_surface():
    import numpy as np

    from exploreai.app import Observation
    from exploreai.app.types import Pose
    from exploreai.exploration.views import FLAT, flatness

    rgb = np.zeros((100, 200, 3), np.uint8)
    box = (80, 30, 120, 70)  # 40 px of a 90° view 3 m away: 1.2 m wide
    flat = np.full((100, 200), np.inf, np.float32)
    flat[30:70, 80:120] = 3.0
    receding = flat.copy()
    receding[30:70, 80:120] = np.linspace(2.5, 3.5, 40, dtype=np.float32)[None, :]  # a face seen at an angle
    holed = flat.copy()
    holed[30:70:2, 80:120:2] = np.inf  # a sprite's transparent pixels show the far background
    pose = Pose(0.0, 1.6, 0.0, 0.0)
    at = lambda depth: Observation(rgb, pose, 90.0, 0, False, depth)  # noqa: E731
    assert flatness(at(flat), box) == 1.0
    assert flatness(at(holed), box) == 1.0  # the background past it is not the object
    assert flatness(at(receding), box) < FLAT
    # a post 0.2 m thick in a box its lamp widens to 1.2 m (a traffic light, a tree's trunk under
    # its canopy): it recedes by 0.1 m from its middle to its edges, under a tenth of the box's
    # width, and is not flat for it (it was, when a tenth of the width was the tolerance)
    post = flat.copy()
    post[30:70, 80:120] = np.inf
    post[30:70, 94:106] = 3.0 - 0.1 * np.sqrt(1 - np.linspace(-1, 1, 12, dtype=np.float32) ** 2)[None, :]
    assert flatness(at(post), box) < FLAT
    # half the box a thing 3 m away, half a wall 40 m behind it: the median lies between them,
    # near no pixel, and there is no judgement (not NaN, which no threshold refuses)
    split = flat.copy()
    split[30:70, 100:120] = 40.0
    assert flatness(at(split), box) is None
    # a box 0.15 m wide at 3 m: a bottle that thin recedes by less than the depth shows (it read
    # flat all round in the oracle's orbit of one), so flat or not, there is no judgement
    assert flatness(at(flat), (98, 30, 103, 70)) is None
    assert flatness(at(flat), (96, 30, 104, 70)) == 1.0  # 0.24 m wide: judged
    assert flatness(at(None), box) is None  # no depth, no judgement: the orbit takes every side


def test_a_solid_object_is_never_taken_for_a_picture_facing_every_viewer():
    # with depth, the table's box recedes from every bearing but its squared-up faces: the orbit
    # still takes four sides (over the six scenes, the oracle's boxes are flat along at most 20° of
    # an orbit; a picture needs 40°)
    with make("world:living-room", width=320, height=180, depth=True) as app:
        detector = OracleDetector(oracle_for(app))
        driver = Driver.start(app)
        assert driver.go_to(3.5, 4.9, within_m=0.25, phase="far") == "reached"
        table = Target("table", 3.5, 3.8, width_m=1.0, height_m=0.75)
        assert centre_on(driver, detector, table) is not None
        result = orbit_capture(driver, detector, table)
    assert result.unsided == ""
    # a round table: its footprint from all round shows no face, so the half-way views come too
    from exploreai.sides import DIAGONAL_OFFSET_DEG
    assert {s.side for s in result.shots if s.confirmed} == {"front", "right", "back", "left", *DIAGONAL_OFFSET_DEG}


def _round_orbit(bearings, shot_bearings, axis=0.0, r=1.5, label="table"):
    """A target at the origin seen from orbit positions at ``bearings`` (each frame's box made out),
    and shots taken for the sides at ``shot_bearings`` (side -> bearing)."""
    import numpy as np

    from exploreai.app.types import Observation, Pose
    from exploreai.exploration.views import CaptureResult, Shot
    from exploreai.perception import Detection

    def frame(b):
        a = math.radians(b)
        obs = Observation(rgb=np.zeros((36, 64, 3), np.uint8), pose=Pose(r * math.sin(a), 1.6, r * math.cos(a),
                                                                          (b + 180.0) % 360, 0.0), hfov_deg=90.0)
        return obs, [Detection(label, 0.9, (28.0, 14.0, 36.0, 22.0))]

    frames = tuple(frame(b) for b in bearings)
    shots = tuple(Shot(side, *frame(b), 0) for side, b in shot_bearings.items())
    return CaptureResult(shots=shots, taken=shots, frames=frames, axis_deg=axis)


def test_a_faceless_targets_front_turns_to_where_four_views_lie_a_quarter_turn_apart():
    """A round table hemmed in by chairs: the way round is blocked from 160° to 210°, so its back
    was taken at an angle, at 150°, 30° from the right's view at 120°... as two views of one side
    for an object whose true front nobody can see. Turned to 330°, four frames the orbit took lie a
    quarter turn apart: they show four sides however the table is turned."""
    from exploreai.exploration.views import free_axis
    from exploreai.sides import heading_to, side_bearing

    reached = [b for b in range(0, 360, 10) if not 160 <= b <= 210]
    result = _round_orbit(reached, {"front": 0, "right": 90, "back": 150, "left": 270})
    out = free_axis(result, "table", Target("table", 0.0, 0.0, 1.0), 5.0, 99)
    assert out.axis_deg == pytest.approx(330.0)
    got = {s.side: heading_to(0.0, 0.0, *s.obs.pose.xz) % 360 for s in out.shots}
    assert got == pytest.approx({side: side_bearing(330.0, side) for side in ("front", "right", "back", "left")})
    assert all(s.confirmed and s.step == 99 for s in out.shots)
    # four views already a quarter turn apart: left as they are
    square = _round_orbit(reached, {"front": 0, "right": 90, "back": 180, "left": 270})
    assert free_axis(square, "table", Target("table", 0.0, 0.0, 1.0), 5.0, 99) is square
    # the front as it is gives four, one from a frame: that frame replaces the view at an angle
    oblique = _round_orbit(range(0, 360, 10), {"front": 0, "right": 90, "back": 150, "left": 270})
    out = free_axis(oblique, "table", Target("table", 0.0, 0.0, 1.0), 5.0, 99)
    assert out.axis_deg == 0.0 and {s.side: round(heading_to(0.0, 0.0, *s.obs.pose.xz)) % 360 for s in out.shots} == \
        {"front": 0, "right": 90, "back": 180, "left": 270}
    # hemmed in behind: no turn gives more than the three views a quarter turn apart it has
    hemmed = _round_orbit([b for b in range(0, 360, 10) if not 100 <= b <= 250], {"front": 0, "right": 90, "left": 270})
    assert free_axis(hemmed, "table", Target("table", 0.0, 0.0, 1.0), 5.0, 99) is hemmed



def test_a_faceless_target_also_gets_the_views_half_way_between_its_sides():
    """A lamp whose maker turned it 45° from the tester's front: the four views a quarter turn
    apart lie on the boundaries between its sides, and a few degrees off put two on one side.
    The half-way views, taken from the orbit's frames, put a view near the middle of every
    quarter of the way round, however it is turned."""
    from exploreai.evaluation.audit import _side_of
    from exploreai.evaluation.manifest import ManifestTarget
    from exploreai.exploration.views import diagonal_views, faceless_views
    from exploreai.sides import DIAGONAL_OFFSET_DEG, angle_diff, front_of, heading_to

    sides = {"front": 2, "right": 94, "back": 178, "left": 272}  # the tester's four, each a few degrees off
    result = _round_orbit(range(0, 360, 10), sides)
    target = Target("table", 0.0, 0.0, 1.0)
    out = diagonal_views(result, "table", target, 99)
    extra = {s.side: round(heading_to(0.0, 0.0, *s.obs.pose.xz)) % 360 for s in out.shots if s.side not in sides}
    assert set(extra) == set(DIAGONAL_OFFSET_DEG)  # each from the orbit's frame nearest its bearing: 5° off
    assert all(abs(angle_diff(DIAGONAL_OFFSET_DEG[name], b)) == pytest.approx(5.0) for name, b in extra.items())
    assert all(s.confirmed and s.step == 99 for s in out.shots if s.side in extra)
    assert out.shots[:4] == result.shots and len(out.taken) == 8

    def shown(res, yaw):  # the sides of a lamp turned to ``yaw`` that the views' stands show
        lamp = ManifestTarget("lamp_1", "lamp", "floor", (0.0, 0.0, 0.0), (0.4, 1.6, 0.4), ("front", "right", "back", "left"),
                              4, "free-standing", yaw_deg=yaw)
        return {_side_of(lamp, (s.obs.pose.x_m, 0.0, s.obs.pose.z_m)) for s in res.shots}

    assert shown(result, 47.0) - {""} != {"front", "right", "back", "left"}  # two of its sides twice
    for yaw in range(0, 360, 15):
        assert {"front", "right", "back", "left"} <= shown(out, float(yaw)), yaw
    # frames that do not make the target out give no half-way view
    blind = replace_frames(result, lambda b: not 110 <= b <= 160)  # none within FILL_DEG of 135°
    assert "back-right" not in {s.side for s in diagonal_views(blind, "table", target, 99).shots}
    # a table's footprint too little seen to judge (no depth here) may hide a face: its front
    # stays where it was squared up, and it gets the half-way views all the same, as a lamp does
    # (round whatever its footprint showed)
    kept = faceless_views(result, "table", target, 5.0, 99)
    assert kept.axis_deg == result.axis_deg and kept.shots == out.shots
    lamp = _round_orbit(range(0, 360, 10), sides, label="lamp")
    assert len(faceless_views(lamp, "lamp", Target("lamp", 0.0, 0.0, 0.4), 5.0, 99).shots) == 8
    # the half-way views give no estimate of the front
    stands = [(s.side, *s.obs.pose.xz) for s in out.shots]
    assert front_of((0.0, 0.0), stands) == pytest.approx(front_of((0.0, 0.0), stands[:4]))


def replace_frames(result, keep):
    """``result`` with only the frames whose bearing from the origin ``keep`` accepts."""
    from dataclasses import replace

    from exploreai.sides import heading_to
    return replace(result, frames=tuple(f for f in result.frames if keep(round(heading_to(0.0, 0.0, *f[0].pose.xz)))))
