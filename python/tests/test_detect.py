"""detect on real and synthetic depth: the same result as `pushgrasp detect`, read in place."""

from collections import Counter

import numpy as np
import pytest

import pushgrasp
from conftest import FRAMES, grabber_files

VGA = dict(fx=525.0, fy=525.0, cx=320.0, cy=240.0)


def detect_frame(frame, **kwargs):
    tiff, _, xml = grabber_files(frame)
    k = pushgrasp.read_camera_info(xml)
    depth = pushgrasp.read_depth_image(tiff, k["depth_scale"])
    return pushgrasp.detect(depth, k["fx"], k["fy"], k["cx"], k["cy"], **kwargs)


def assert_same_as_cli(result, report):
    assert result.status == report["status"]
    assert result.backend == report["backend"]
    assert (result.width, result.height) == (report["width"], report["height"])
    assert result.num_valid_points == report["num_valid_points"]
    assert result.num_outliers == report["num_outliers"]
    assert result.num_ground_points == report["num_ground_points"]
    segments = report["segments"]
    assert len(result.segments["id"]) == len(segments)
    assert list(result.segments["id"]) == [s["id"] for s in segments]
    assert list(result.segments["verdict"]) == [s["verdict"] for s in segments]
    assert list(result.segments["num_points"]) == [s["num_points"] for s in segments]
    if segments:
        np.testing.assert_allclose(
            result.segments["box_size"], [s["box"]["size"] for s in segments], atol=1e-6
        )
        np.testing.assert_allclose(
            result.segments["box_center"], [s["box"]["center"] for s in segments], atol=1e-6
        )
        np.testing.assert_allclose(
            result.segments["box_yaw"], [s["box"]["yaw"] for s in segments], atol=1e-6
        )
    hyps = report["hypotheses"]
    assert len(result.hypotheses["position"]) == len(hyps)
    if hyps:
        np.testing.assert_allclose(
            result.hypotheses["position"], [h["position"] for h in hyps], atol=1e-6
        )
        np.testing.assert_allclose(
            result.hypotheses["quaternion"], [h["quaternion"] for h in hyps], atol=1e-6
        )
        assert list(result.hypotheses["segment"]) == [h["segment"] for h in hyps]
    np.testing.assert_allclose(result.plane[:3], report["plane"]["normal"], atol=1e-6)
    np.testing.assert_allclose(result.plane[3], report["plane"]["d"], atol=1e-6)


@pytest.mark.parametrize("frame", FRAMES)
def test_real_tiff_agrees_with_the_cli(frame, cli_detect):
    tiff, _, xml = grabber_files(frame)
    assert_same_as_cli(detect_frame(frame), cli_detect(tiff, "--intrinsics", xml))


def test_real_tiff_with_a_known_plane_and_the_pcl_backend_agree_with_the_cli(cli_detect):
    tiff, _, xml = grabber_files(FRAMES[0])
    plane = detect_frame(FRAMES[0]).plane
    plane_arg = ",".join(repr(float(v)) for v in plane)  # exactly the float32 values
    with_plane = detect_frame(FRAMES[0], plane=plane)
    assert_same_as_cli(with_plane, cli_detect(tiff, "--intrinsics", xml, "--plane", plane_arg))
    pcl = detect_frame(FRAMES[0], backend="pcl")
    assert pcl.backend == "pcl"
    assert_same_as_cli(pcl, cli_detect(tiff, "--intrinsics", xml, "--backend", "pcl"))


def test_real_tiff_without_the_cli_segments_the_box_and_grasps_only_graspable_segments():
    # The CLI-free check of the above (the CLI comparison is skipped when it is not built): every
    # nonzero pixel of the TIFF is a valid point, the frame holds graspable and ungraspable
    # segments (the box and the laptop are too large), and every hypothesis is on a graspable one.
    r = detect_frame(FRAMES[0])
    depth = pushgrasp.read_depth_image(grabber_files(FRAMES[0])[0])
    assert r.status == "ok"
    assert r.num_valid_points == np.count_nonzero(depth > 0)
    verdicts = Counter(r.segments["verdict"])
    assert verdicts["graspable"] >= 1
    assert verdicts["too_wide"] + verdicts["too_tall"] >= 1
    assert set(verdicts) <= {"graspable", "too_small", "too_tall", "too_wide", "too_few_points"}
    graspable = r.segments["id"][r.segments["verdict"] == "graspable"]
    assert set(r.hypotheses["segment"]) == set(graspable)


def test_real_capture_intrinsics_come_from_the_grabber_xml():
    k = pushgrasp.read_camera_info(grabber_files(FRAMES[0])[2])
    assert (k["fx"], k["fy"], k["cx"], k["cy"]) == (525.0, 525.0, 320.0, 240.0)
    assert k["depth_scale"] == pytest.approx(0.001)
    assert (k["width"], k["height"]) == (0, 0)  # the XML gives no size: the image does
    assert k["X_WC"] is None


def test_the_pcd_route_gives_the_tiff_result():
    tiff, pcd, _ = grabber_files(FRAMES[0])
    cloud = pushgrasp.load_pcd(pcd)
    depth = np.ascontiguousarray(np.nan_to_num(cloud[..., 2], nan=0.0))
    from_pcd = pushgrasp.detect(depth, **VGA)
    from_tiff = detect_frame(FRAMES[0])
    assert list(from_pcd.segments["verdict"]) == list(from_tiff.segments["verdict"])
    assert list(from_pcd.segments["num_points"]) == list(from_tiff.segments["num_points"])
    np.testing.assert_allclose(
        from_pcd.hypotheses["position"], from_tiff.hypotheses["position"], atol=1e-5
    )


def test_labels_are_the_segments_pixels():
    r = detect_frame(FRAMES[0])
    assert r.labels.dtype == np.uint16 and r.labels.shape == (480, 640)
    counts = np.bincount(r.labels.ravel(), minlength=len(r.segments["id"]) + 1)
    assert list(counts[1:]) == list(r.segments["num_points"])
    assert counts.size == len(r.segments["id"]) + 1


def test_depth_is_read_in_place():
    depth = pushgrasp.read_depth_image(grabber_files(FRAMES[0])[0])
    address, height, width = pushgrasp._depth_view(depth)
    assert address == depth.ctypes.data
    assert (height, width) == depth.shape
    depth.setflags(write=False)  # nothing is written to it either
    assert pushgrasp.detect(depth, **VGA).status == "ok"
    # A view into a larger buffer is read where it is: the rows of a C-contiguous slab.
    slab = np.zeros((960, 640), np.float32)
    view = slab[240:720]
    view[:] = depth
    assert pushgrasp._depth_view(view)[0] == view.ctypes.data
    direct = pushgrasp.detect(depth, **VGA).segments["id"]
    np.testing.assert_array_equal(pushgrasp.detect(view, **VGA).segments["id"], direct)


def test_a_detector_keeps_giving_the_same_result():
    depth = pushgrasp.read_depth_image(grabber_files(FRAMES[0])[0])
    detector = pushgrasp.Detector()
    once = pushgrasp.detect(depth, **VGA)
    for _ in range(3):
        again = detector.detect(depth, **VGA)
        assert list(again.segments["verdict"]) == list(once.segments["verdict"])
        np.testing.assert_array_equal(again.hypotheses["position"], once.hypotheses["position"])
        np.testing.assert_array_equal(again.labels, once.labels)
    # Another frame size in between does not disturb it.
    small = np.ascontiguousarray(depth[::2, ::2])
    assert detector.detect(small, 262.5, 262.5, 160.0, 120.0).status == "ok"
    np.testing.assert_array_equal(detector.detect(depth, **VGA).labels, once.labels)


def block_scene(noise_m=0.0):
    """A 5 x 4 x 3 cm block on a floor 1 m below a camera looking straight down."""
    h, w = 480, 640
    u, v = np.meshgrid(np.arange(w), np.arange(h))
    top = 0.97
    x, y = (u - 320) / 525 * top, (v - 240) / 525 * top
    depth = np.full((h, w), 1.0, np.float32)
    block = (np.abs(x - 0.05) < 0.025) & (np.abs(y - 0.02) < 0.02)
    depth[block] = top
    if noise_m:
        depth += np.random.default_rng(1).normal(0, noise_m, depth.shape).astype(np.float32)
    return depth, block


@pytest.mark.parametrize("noise_m", [0.0, 0.001])
def test_a_block_on_the_floor_is_one_graspable_segment(noise_m):
    depth, block = block_scene(noise_m)
    r = pushgrasp.detect(depth, **VGA)
    assert r.status == "ok"
    np.testing.assert_allclose(r.plane, [0, 0, -1, 1], atol=2e-3)  # n toward the camera
    assert list(r.segments["verdict"]) == ["graspable"]
    length, width, height = r.segments["box_size"][0]
    assert 0.035 < length <= 0.05 and 0.028 < width <= 0.04  # trimmed: a little inside
    assert height == pytest.approx(0.03, abs=3e-3)
    np.testing.assert_allclose(r.segments["box_center"][0], [0.05, 0.02, 0.985], atol=3e-3)
    # Two orientations, closing across the width and across the length, approaching along +z of C
    # (into the floor).
    assert len(r.hypotheses["position"]) == 2
    centre = r.segments["box_center"][0]
    np.testing.assert_allclose(r.hypotheses["position"], [centre, centre], atol=1e-6)
    for (qw, qx, qy, qz), opening in zip(r.hypotheses["quaternion"], r.hypotheses["opening"]):
        assert qw * qw + qx * qx + qy * qy + qz * qz == pytest.approx(1.0, abs=1e-5)
        approach = [2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx), 1 - 2 * (qx * qx + qy * qy)]
        np.testing.assert_allclose(approach, [0, 0, 1], atol=1e-3)
        assert opening in (pytest.approx(length, abs=1e-3), pytest.approx(width, abs=1e-3))
    assert not r.labels[~block].any()
    assert (r.labels[block] == 1).mean() > 0.75  # the outlier test takes some of the rim


def test_config_changes_the_result():
    strict = pushgrasp.Config.from_yaml_string("segmentation: {cluster: {min_points: 1000}}")
    r = detect_frame(FRAMES[0], config=strict)
    assert len(r.segments["id"]) > 0
    assert all(n >= 1000 for n in r.segments["num_points"])
    assert len(r.segments["id"]) < len(detect_frame(FRAMES[0]).segments["id"])


def test_result_arrays_have_the_documented_shapes():
    r = detect_frame(FRAMES[0])
    n, m = len(r.segments["id"]), len(r.hypotheses["position"])
    expected = {
        "id": (np.int32, (n,)),
        "num_points": (np.int32, (n,)),
        "centroid": (np.float32, (n, 3)),
        "max_height": (np.float32, (n,)),
        "box_center": (np.float32, (n, 3)),
        "box_size": (np.float32, (n, 3)),
        "box_yaw": (np.float32, (n,)),
    }
    for key, (dtype, shape) in expected.items():
        assert r.segments[key].dtype == dtype and r.segments[key].shape == shape, key
    assert r.segments["verdict"].dtype.kind == "U" and r.segments["verdict"].shape == (n,)
    assert r.hypotheses["position"].shape == (m, 3)
    assert r.hypotheses["quaternion"].shape == (m, 4)
    assert r.hypotheses["segment"].shape == (m,) and r.hypotheses["opening"].shape == (m,)
    np.testing.assert_allclose(np.linalg.norm(r.hypotheses["quaternion"], axis=1), 1, atol=1e-5)
    assert r.plane.shape == (4,) and r.X_CP.shape == (4, 4)
    assert set(r.timing_ms) == {
        "outlier_removal",
        "plane",
        "clustering",
        "segmentation",
        "hypotheses",
        "total",
    }
    assert f"{n} segments" in repr(r)


def test_one_detector_shared_by_threads_gives_each_the_same_result():
    from concurrent.futures import ThreadPoolExecutor

    depths = [pushgrasp.read_depth_image(grabber_files(f)[0]) for f in FRAMES]
    expected = [pushgrasp.detect(d, **VGA) for d in depths]
    detector = pushgrasp.Detector()
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda i: detector.detect(depths[i % 3], **VGA), range(12)))
    for i, r in enumerate(results):
        want = expected[i % 3]
        np.testing.assert_array_equal(r.labels, want.labels)
        np.testing.assert_array_equal(r.hypotheses["position"], want.hypotheses["position"])
