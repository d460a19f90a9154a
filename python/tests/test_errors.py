"""Bad input is a Python exception naming what is wrong, or a status; never a crash."""

import numpy as np
import pytest

import pushgrasp

VGA = dict(fx=525.0, fy=525.0, cx=320.0, cy=240.0)


def flat(h=480, w=640, z=1.0):
    return np.full((h, w), z, np.float32)


@pytest.mark.parametrize(
    "depth, match",
    [
        (flat().astype(np.float64), "float32"),
        (flat().astype(np.uint16), "float32"),
        (flat().astype(">f4"), "native byte order"),
        (flat().tolist(), "numpy.ndarray"),
        (None, "numpy.ndarray"),
    ],
    ids=["float64", "uint16", "big-endian", "list", "None"],
)
def test_a_depth_that_would_need_a_conversion_is_a_type_error(depth, match):
    with pytest.raises(TypeError, match=match):
        pushgrasp.detect(depth, **VGA)


def unaligned():
    buffer = np.zeros(480 * 640 * 4 + 1, np.uint8)
    return np.frombuffer(buffer.data, np.float32, 480 * 640, offset=1).reshape(480, 640)


@pytest.mark.parametrize(
    "depth, match",
    [
        (flat()[:, ::2], "C-contiguous"),
        (np.asfortranarray(flat()), "C-contiguous"),
        (flat()[None], "2-D"),
        (flat().ravel(), "2-D"),
        (np.ones((), np.float32), "2-D"),
        (np.zeros((0, 0), np.float32), "empty"),
        (np.zeros((0, 640), np.float32), "empty"),
        (np.zeros((480, 0), np.float32), "empty"),
        (unaligned(), "aligned"),
    ],
    ids=["strided", "fortran", "3-D", "1-D", "0-D", "0x0", "0xW", "Hx0", "unaligned"],
)
def test_a_depth_of_the_wrong_shape_or_layout_is_a_value_error(depth, match):
    with pytest.raises(ValueError, match=match):
        pushgrasp.detect(depth, **VGA)


@pytest.mark.parametrize(
    "field, value",
    [
        ("fx", -525.0),
        ("fx", 0.0),
        ("fy", float("nan")),
        ("fx", float("inf")),
        ("cx", float("nan")),
        ("cy", float("inf")),
    ],
)
def test_bad_intrinsics_are_a_value_error_naming_the_field(field, value):
    with pytest.raises(ValueError, match=f"intrinsics.{field}"):
        pushgrasp.detect(flat(), **{**VGA, field: value})


def test_intrinsics_must_be_numbers():
    with pytest.raises(TypeError):
        pushgrasp.detect(flat(), "525", 525.0, 320.0, 240.0)


@pytest.mark.parametrize("fill", [np.nan, 0.0, -1.0, np.inf, -np.inf])
def test_a_frame_without_valid_depth_is_a_status_not_an_error(fill):
    r = pushgrasp.detect(np.full((480, 640), fill, np.float32), **VGA)
    assert r.status == "no_valid_points"
    assert r.num_valid_points == 0
    assert len(r.segments["id"]) == 0 and r.segments["centroid"].shape == (0, 3)
    assert r.hypotheses["position"].shape == (0, 3)
    assert r.labels.shape == (480, 640) and not r.labels.any()


@pytest.mark.parametrize("shape", [(1, 1), (2, 2), (3, 5), (1, 640), (640, 1)])
def test_tiny_frames_run(shape):
    r = pushgrasp.detect(flat(*shape), **VGA)
    assert r.status in ("no_plane", "ok")
    assert r.labels.shape == shape
    # One row or one column is not an organized image: the PCL backend takes it, as in the CLI.
    assert r.backend == ("pcl" if shape[0] == 1 else "organized")


def test_noise_and_mixed_invalid_pixels_run():
    rng = np.random.default_rng(7)
    depth = rng.uniform(0.2, 3.0, (480, 640)).astype(np.float32)
    depth[rng.random(depth.shape) < 0.3] = np.nan
    depth[rng.random(depth.shape) < 0.1] = -2.0
    depth[rng.random(depth.shape) < 0.05] = np.inf
    r = pushgrasp.detect(depth, **VGA)
    assert r.status in ("ok", "no_plane")
    assert 0 < r.num_valid_points < 480 * 640 * 0.7


def test_backend_must_be_known():
    with pytest.raises(ValueError, match="backend must be 'organized' or 'pcl', got 'gpu'"):
        pushgrasp.detect(flat(), **VGA, backend="gpu")
    with pytest.raises(ValueError, match="backend"):
        pushgrasp.Detector(backend="")


def test_config_must_be_a_config():
    with pytest.raises(TypeError):
        pushgrasp.detect(flat(), **VGA, config="segmentation: {}")


@pytest.mark.parametrize(
    "plane, error, match",
    [
        ((0, 0, 0, 1), ValueError, "normal"),
        ((0, 0, np.nan, 1), ValueError, "normal"),
        ((0, 0, 1, np.inf), ValueError, "finite"),
        ((0, 0, 1), ValueError, "4 numbers"),
        ("a plane", TypeError, "plane"),
    ],
)
def test_a_bad_plane_names_it(plane, error, match):
    with pytest.raises(error, match=match):
        pushgrasp.detect(flat(), **VGA, plane=plane)
