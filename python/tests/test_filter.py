"""TemporalFilter: core's spatio-temporal filter over a stream of detect results."""

import numpy as np
import pytest

import pushgrasp
from conftest import FRAMES, grabber_files
from test_detect import detect_frame


@pytest.fixture(scope="module")
def results():
    return [detect_frame(f) for f in FRAMES]


def test_a_hypothesis_needs_l_min_frames_of_support(results):
    f = pushgrasp.TemporalFilter()  # kappa 10, l_min 5
    assert f.kappa == 10 and f.num_frames == 0
    assert len(f.filtered()["position"]) == 0
    for _ in range(4):
        f.push(results[0])
    assert len(f.filtered()["position"]) == 0  # support 4 < l_min
    f.push(results[0])
    theta = f.filtered()
    assert len(theta["position"]) > 0
    assert (theta["support"] >= 5).all()
    # Every kept pose is one of the frame's hypotheses.
    frame = results[0].hypotheses["position"]
    for p in theta["position"]:
        assert np.min(np.linalg.norm(frame - p, axis=1)) < 1e-6
    assert set(theta) == {
        "segment", "position", "quaternion", "opening", "support", "cluster_size", "frame_age"
    }


def test_the_stream_gives_what_detect_gives_on_several_frames(tmp_path, results, cli_detect):
    config_file = tmp_path / "config.yaml"
    config_file.write_text("filter: {l_min: 2}\n")
    config = pushgrasp.Config.from_yaml(config_file)
    f = pushgrasp.TemporalFilter(config)
    for r in results:
        f.push(r)
    theta = f.filtered()
    tiffs = [grabber_files(frame)[0] for frame in FRAMES]
    xml = grabber_files(FRAMES[0])[2]  # the three frames' files are the same
    report = cli_detect(*tiffs, "--intrinsics", xml, "--config", config_file)
    expected = report["filtered_hypotheses"]
    assert len(expected) > 0
    assert list(theta["support"]) == [h["support"] for h in expected]
    assert list(theta["frame_age"]) == [h["frame_age"] for h in expected]
    np.testing.assert_allclose(theta["position"], [h["position"] for h in expected], atol=1e-6)
    np.testing.assert_allclose(theta["quaternion"], [h["quaternion"] for h in expected], atol=1e-6)


def test_hypotheses_as_arrays_filter_like_the_results(results):
    config = pushgrasp.Config.from_yaml_string("filter: {l_min: 2}")
    from_results, from_arrays = pushgrasp.TemporalFilter(config), pushgrasp.TemporalFilter(config)
    for r in results:
        from_results.push(r)
        from_arrays.push(r.hypotheses)
    a, b = from_results.filtered(), from_arrays.filtered()
    assert list(a["support"]) == list(b["support"])
    np.testing.assert_allclose(a["position"], b["position"], atol=1e-6)
    # Only positions and quaternions are needed.
    minimal = pushgrasp.TemporalFilter(config)
    for r in results:
        minimal.push({"position": r.hypotheses["position"].tolist(),
                      "quaternion": r.hypotheses["quaternion"]})
    assert list(minimal.filtered()["support"]) == list(a["support"])
    assert (minimal.filtered()["segment"] == 0).all()


def test_kappa_bounds_the_frames_and_clear_forgets_them(results):
    f = pushgrasp.TemporalFilter(pushgrasp.Config.from_yaml_string("filter: {kappa: 3, l_min: 1}"))
    for _ in range(5):
        f.push(results[0])
    assert f.num_frames == 3
    assert f.filtered()["support"].max() == 3
    f.clear()
    assert f.num_frames == 0 and len(f.filtered()["position"]) == 0


def test_x_fc_expresses_the_hypotheses_in_another_frame(results):
    config = pushgrasp.Config.from_yaml_string("filter: {l_min: 1}")
    X_FC = np.eye(4)
    X_FC[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]  # a quarter turn about z
    X_FC[:3, 3] = [1.0, 2.0, 3.0]
    in_c, in_f = pushgrasp.TemporalFilter(config), pushgrasp.TemporalFilter(config)
    in_c.push(results[0])
    in_f.push(results[0], X_FC=X_FC)
    p_c, p_f = in_c.filtered()["position"], in_f.filtered()["position"]
    np.testing.assert_allclose(p_f, p_c @ X_FC[:3, :3].T + X_FC[:3, 3], atol=1e-5)


@pytest.mark.parametrize(
    "hypotheses, error, match",
    [
        ({"position": np.zeros((2, 2)), "quaternion": np.zeros((2, 4))}, ValueError, r"\(M, 3\)"),
        ({"position": np.zeros((2, 3)), "quaternion": np.ones((3, 4))}, ValueError, "quaternion"),
        (
            {"position": np.zeros((1, 3)), "quaternion": np.zeros((1, 4))},
            ValueError,
            r"quaternion\[0\] must be finite and non-zero",
        ),
        (
            {"position": [[0, 0, np.nan]], "quaternion": [[1, 0, 0, 0]]},
            ValueError,
            r"position\[0\] is not finite",
        ),
        ({"position": np.zeros((1, 3))}, ValueError, "quaternion"),
        (
            {"position": [[0, 0, 1]], "quaternion": [[1, 0, 0, 0]], "segment": [1, 2]},
            ValueError,
            "segment",
        ),
        ({"position": "here", "quaternion": [[1, 0, 0, 0]]}, TypeError, "position"),
        ([1, 2, 3], TypeError, "push"),
    ],
)
def test_bad_hypotheses_are_errors_naming_the_field(hypotheses, error, match):
    with pytest.raises(error, match=match):
        pushgrasp.TemporalFilter().push(hypotheses)


@pytest.mark.parametrize(
    "X_FC", [np.eye(3), 2 * np.eye(4), np.full((4, 4), np.nan), np.diag([1.0, 1.0, -1.0, 1.0])]
)
def test_x_fc_must_be_a_rigid_transform(results, X_FC):
    with pytest.raises(ValueError, match="X_FC"):
        pushgrasp.TemporalFilter().push(results[0], X_FC=X_FC)


def test_bad_filter_parameters_are_value_errors():
    with pytest.raises(ValueError, match="filter.eps_T_m"):
        pushgrasp.Config.from_yaml_string("filter: {eps_T_m: 0}")
