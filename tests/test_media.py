"""Videos are encoded on a background thread: every frame arrives, in order, and errors surface."""

import numpy as np
import pytest

from exploreai.errors import ExploreAIError
from exploreai.media import VideoWriter, write_video


def test_a_video_holds_every_frame_in_order(tmp_path):
    import cv2

    frames = []
    for k in range(40):
        rgb = np.zeros((90, 160, 3), np.uint8)
        rgb[:, :, 0] = 6 * k  # red ramps up frame by frame
        frames.append(rgb)
    buffer = np.zeros((90, 160, 3), np.uint8)
    with VideoWriter(tmp_path / "v.mp4", fps=5.0, queue_frames=4) as video:
        for rgb in frames:
            buffer[:] = rgb  # one reused buffer: what was written must not change with it
            video.write(buffer)
    assert video.frames == 40
    cap = cv2.VideoCapture(str(tmp_path / "v.mp4"))
    reds = []
    while True:
        ok, bgr = cap.read()
        if not ok:
            break
        reds.append(float(bgr[..., 2].mean()))
    cap.release()
    assert len(reds) == 40
    assert all(abs(r - 6 * k) < 8 for k, r in enumerate(reds)), reds


def test_an_empty_video_is_an_error(tmp_path):
    with pytest.raises(ExploreAIError, match="no frames"):
        write_video(tmp_path / "none.mp4", [])
