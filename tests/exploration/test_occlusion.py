"""Is a place hidden from the camera? (exploreai.exploration.occlusion): depth along the line of sight."""

from __future__ import annotations

import numpy as np

from exploreai.app.types import Observation, Pose
from exploreai.exploration.occlusion import hidden_by


def _obs(depth, yaw=0.0):
    return Observation(rgb=np.zeros((180, 320, 3), np.uint8), pose=Pose(0.0, 1.6, 0.0, yaw), hfov_deg=90.0,
                       depth_m=np.asarray(depth, np.float32))


def test_gone_is_seen_past_hidden_is_seen_in_front_of():
    place, y, width = (0.0, 4.0), 0.4, 0.6  # 4 m ahead, low
    # the object removed: the camera sees the wall 7 m off through its place
    assert hidden_by(_obs(np.full((180, 320), 7.0)), place, y, width) is None
    # the object there (its near face at 3.7 m): in plain sight, not hidden
    assert hidden_by(_obs(np.full((180, 320), 3.7)), place, y, width) is None
    # crates 2 m off stand in front of it
    crates = hidden_by(_obs(np.full((180, 320), 2.0)), place, y, width)
    assert crates is not None and abs(crates - 2.0) < 1e-6
    # something nearer only beside the line of sight does not hide it
    side = np.full((180, 320), 7.0)
    side[:, :40] = 1.0
    assert hidden_by(_obs(side), place, y, width) is None


def test_out_of_frame_behind_or_no_depth_says_nothing():
    near = np.full((180, 320), 1.0)
    assert hidden_by(_obs(near, yaw=180.0), (0.0, 4.0), 0.4, 0.6) is None  # behind the camera
    assert hidden_by(_obs(near, yaw=80.0), (0.0, 4.0), 0.4, 0.6) is None  # outside the field of view
    no_depth = Observation(rgb=np.zeros((180, 320, 3), np.uint8), pose=Pose(0.0, 1.6, 0.0, 0.0), hfov_deg=90.0)
    assert hidden_by(no_depth, (0.0, 4.0), 0.4, 0.6) is None


def test_the_place_is_looked_for_in_its_own_rows():
    # 1.2 m below the eye 4 m ahead: about row 138 of 180 (focal 160 px)
    place, y, width = (0.0, 4.0), 0.4, 0.6
    above = np.full((180, 320), 7.0)
    above[:60, :] = 1.0  # something near, high in the frame only (a beam overhead)
    assert hidden_by(_obs(above), place, y, width) is None
    low = np.full((180, 320), 7.0)
    low[120:160, :] = 1.5  # a low wall across its rows
    assert hidden_by(_obs(low), place, y, width) == 1.5
