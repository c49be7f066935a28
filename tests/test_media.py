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


def test_a_video_is_h264_in_yuv420p_so_browsers_play_it(tmp_path):
    import imageio_ffmpeg

    write_video(tmp_path / "v.mp4", [np.full((90, 160, 3), 40 * k, np.uint8) for k in range(6)], fps=5.0)
    reader = imageio_ffmpeg.read_frames(str(tmp_path / "v.mp4"))
    meta = next(reader)
    reader.close()
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p") and meta["size"] == (160, 90), meta
    with pytest.raises(ExploreAIError, match="even frame size"):
        write_video(tmp_path / "odd.mp4", [np.zeros((91, 160, 3), np.uint8)])


def test_an_empty_video_is_an_error(tmp_path):
    with pytest.raises(ExploreAIError, match="no frames"):
        write_video(tmp_path / "none.mp4", [])


def test_image_writer_writes_in_the_background_and_names_a_failed_file(tmp_path):
    import cv2

    from exploreai.media import ImageWriter

    rgb = np.zeros((20, 30, 3), np.uint8)
    rgb[..., 0] = 200  # red, to check the channel order on disk
    with ImageWriter() as images:
        for k in range(5):
            images.write(tmp_path / "views" / f"v{k}.png", rgb)
        images.flush()
        assert sorted(p.name for p in (tmp_path / "views").iterdir()) == [f"v{k}.png" for k in range(5)]
    assert cv2.imread(str(tmp_path / "views" / "v0.png"))[0, 0].tolist() == [0, 0, 200]  # BGR on disk
    (tmp_path / "file").write_text("not a folder")
    images = ImageWriter()
    images.write(tmp_path / "file" / "x.png", rgb)
    images.write(tmp_path / "y.png", rgb)  # queued after the failure: not written either
    with pytest.raises(ExploreAIError, match="file/x.png.*nor any queued after it"):
        images.flush()
    with pytest.raises(ExploreAIError, match="file/x.png"):  # the failure stays reported
        images.close()
    assert not (tmp_path / "y.png").exists()


def test_an_encoder_failure_stays_reported_until_close(tmp_path):
    video = VideoWriter(tmp_path / "v.mp4", fps=5.0)
    video.write(np.zeros((90, 160, 3), np.uint8))
    with pytest.raises(ExploreAIError, match="every frame must be 160x90"):
        video.write(np.zeros((80, 160, 3), np.uint8))
    video._error = RuntimeError("ffmpeg died")  # as the encoder thread records a failure
    with pytest.raises(ExploreAIError, match="ffmpeg died"):
        video.write(np.zeros((90, 160, 3), np.uint8))
    with pytest.raises(ExploreAIError, match="ffmpeg died"):  # not swallowed by the first report
        video.close()
