"""Config: the YAML of `pushgrasp config` and `detect --config`, through io's loader."""

import json

import pytest

import pushgrasp
from conftest import FRAMES, grabber_files
from test_detect import assert_same_as_cli, detect_frame


def test_the_defaults_are_what_pushgrasp_config_prints(cli):
    assert pushgrasp.Config().to_yaml() == cli("config")
    assert repr(pushgrasp.Config()) == "pushgrasp.Config() (defaults)"


def test_a_config_file_reads_back_to_the_same_config(tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text("segmentation:\n  cluster:\n    tolerance_m: 0.02\nfilter: {kappa: 4}\n")
    config = pushgrasp.Config.from_yaml(path)
    text = config.to_yaml()
    assert "tolerance_m: 0.02" in text and "kappa: 4" in text
    assert config != pushgrasp.Config()
    assert pushgrasp.Config.from_yaml_string(text) == config
    assert str(config) == text
    assert pushgrasp.TemporalFilter(config).kappa == 4


def test_json_is_yaml_too():
    config = pushgrasp.Config.from_yaml_string(json.dumps({"grasp": {"trim_fraction": 0.1}}))
    assert "trim_fraction: 0.1" in config.to_yaml()


def test_a_config_file_gives_what_detect_config_gives(tmp_path, cli_detect):
    path = tmp_path / "config.yaml"
    path.write_text("segmentation: {cluster: {min_points: 200}}\ngrasp: {trim_fraction: 0.1}\n")
    tiff, _, xml = grabber_files(FRAMES[1])
    r = detect_frame(FRAMES[1], config=pushgrasp.Config.from_yaml(path))
    assert all(n >= 200 for n in r.segments["num_points"])
    assert_same_as_cli(r, cli_detect(tiff, "--intrinsics", xml, "--config", path))


@pytest.mark.parametrize(
    "text, match",
    [
        (
            "segmentation: {cluster: {tolerance: 0.01}}",
            r"segmentation\.cluster\.tolerance'.*tolerance_m",
        ),
        ("filter: {kappa: 0}", r"filter\.kappa"),
        ("filter: {eps_A_rad: 4.0}", r"filter\.eps_A_rad"),
        ("grasp: {both_orientations: maybe}", r"grasp\.both_orientations"),
        ("segmentation: 3", r"segmentation"),
        ("[1, 2]", "map"),
        ("segmentation: {cluster: {tolerance_m: [}", "<string>"),
    ],
    ids=["unknown key", "kappa 0", "eps_A range", "wrong type", "not a map", "list", "syntax"],
)
def test_a_bad_config_is_a_config_error_naming_the_key(text, match):
    with pytest.raises(pushgrasp.ConfigError, match=match):
        pushgrasp.Config.from_yaml_string(text)
    assert issubclass(pushgrasp.ConfigError, ValueError)


def test_a_bad_config_file_names_the_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("filter: {l_min: -1}\n")
    with pytest.raises(ValueError, match=r"bad\.yaml.*filter\.l_min"):
        pushgrasp.Config.from_yaml(path)
    path.write_text("filter: {l_min: [\n")  # YAML syntax: a malformed file, as in the CLI
    with pytest.raises(pushgrasp.IoError, match=r"bad\.yaml"):
        pushgrasp.Config.from_yaml(path)
    with pytest.raises(FileNotFoundError):
        pushgrasp.Config.from_yaml(tmp_path / "missing.yaml")
    with pytest.raises(OSError):
        pushgrasp.Config.from_yaml(tmp_path)  # a folder
