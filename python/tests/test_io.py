"""load_pcd, read_depth_image, read_camera_info: io's readers; errors as OSError or ValueError."""

import errno
import shutil

import numpy as np
import pytest

import pushgrasp
from conftest import DATA, FRAMES, grabber_files


def test_an_organized_pcd_is_h_w_3_and_matches_its_depth_image():
    tiff, pcd, _ = grabber_files(FRAMES[0])
    cloud = pushgrasp.load_pcd(pcd)
    assert cloud.dtype == np.float32 and cloud.shape == (480, 640, 3)
    depth = pushgrasp.read_depth_image(tiff)
    holes = np.isnan(cloud[..., 2])
    np.testing.assert_array_equal(holes, depth == 0)  # the same frame: NaN where depth is 0
    np.testing.assert_allclose(cloud[..., 2][~holes], depth[~holes], atol=1e-6)
    # Pixel (u, v) at [v, u], through the XML's intrinsics.
    v, u = 300, 400
    z = cloud[v, u, 2]
    expected = [(u - 320) / 525 * z, (v - 240) / 525 * z]
    np.testing.assert_allclose(cloud[v, u, :2], expected, atol=1e-6)


def test_an_unorganized_pcd_is_n_3():
    cloud = pushgrasp.load_pcd(DATA / "pcl" / "milk.pcd")
    assert cloud.dtype == np.float32 and cloud.shape == (13704, 3)
    assert np.isfinite(cloud).all()


def test_a_depth_image_is_float32_metres():
    depth = pushgrasp.read_depth_image(grabber_files(FRAMES[0])[0])
    assert depth.dtype == np.float32 and depth.shape == (480, 640)
    assert depth.flags["C_CONTIGUOUS"] and depth.flags["WRITEABLE"]
    assert 0.5 < depth[depth > 0].min() < depth.max() < 2.0
    in_mm = pushgrasp.read_depth_image(grabber_files(FRAMES[0])[0], depth_scale=1.0)
    np.testing.assert_allclose(in_mm, depth * 1000, rtol=1e-6)


@pytest.mark.parametrize(
    "read", [pushgrasp.load_pcd, pushgrasp.read_depth_image, pushgrasp.read_camera_info]
)
def test_a_missing_file_is_file_not_found(read, tmp_path):
    missing = tmp_path / "nothing.here"
    with pytest.raises(FileNotFoundError) as e:
        read(missing)
    assert e.value.errno == errno.ENOENT and e.value.filename == str(missing)


def test_a_corrupt_pcd_is_an_io_error_naming_the_file(tmp_path):
    garbage = tmp_path / "garbage.pcd"
    garbage.write_bytes(b"not a point cloud\n" * 10)
    with pytest.raises(pushgrasp.IoError, match="garbage.pcd"):
        pushgrasp.load_pcd(garbage)
    truncated = tmp_path / "truncated.pcd"
    data = grabber_files(FRAMES[0])[1].read_bytes()
    truncated.write_bytes(data[: len(data) // 2])
    with pytest.raises(OSError, match="truncated.pcd"):
        pushgrasp.load_pcd(truncated)
    assert issubclass(pushgrasp.IoError, OSError)


def test_a_depth_image_that_is_not_16_bit_grey_is_an_io_error(tmp_path):
    text = tmp_path / "depth.png"
    text.write_text("hello")
    with pytest.raises(pushgrasp.IoError, match="depth.png"):
        pushgrasp.read_depth_image(text)
    pcd_named_tiff = tmp_path / "depth.tiff"
    shutil.copy(grabber_files(FRAMES[0])[1], pcd_named_tiff)
    with pytest.raises(OSError, match="depth.tiff"):
        pushgrasp.read_depth_image(pcd_named_tiff)


@pytest.mark.parametrize("scale", [0.0, -0.001, float("nan"), float("inf")])
def test_a_bad_depth_scale_is_a_value_error(scale):
    with pytest.raises(ValueError, match="depth_scale"):
        pushgrasp.read_depth_image(grabber_files(FRAMES[0])[0], depth_scale=scale)


def test_a_camera_yaml_is_read_with_its_pose(tmp_path):
    camera = tmp_path / "camera.yaml"
    camera.write_text(
        "width: 64\nheight: 48\nfx: 50.0\nfy: 51.0\ncx: 31.5\ncy: 23.5\ndepth_scale: 0.0001\n"
        "X_WC: {translation: [1, 2, 3], quaternion: [0, 1, 0, 0]}\n"
    )
    k = pushgrasp.read_camera_info(camera)
    fields = ("width", "height", "fx", "fy", "cx", "cy")
    assert [k[f] for f in fields] == [64, 48, 50, 51, 31.5, 23.5]
    assert k["depth_scale"] == pytest.approx(1e-4)
    X_WC = [[1, 0, 0, 1], [0, -1, 0, 2], [0, 0, -1, 3], [0, 0, 0, 1]]  # a half turn about x
    np.testing.assert_allclose(k["X_WC"], X_WC)
    camera.write_text("fx: -1.0\nfy: 51.0\ncx: 31.5\ncy: 23.5\n")
    with pytest.raises(pushgrasp.ConfigError, match="'fx' must be finite and > 0"):
        pushgrasp.read_camera_info(camera)
