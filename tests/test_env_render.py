"""Rendering: rgb_array frames of the scalar and vector envs, Gymnasium's RecordVideo, the
`tether-env render` clip, and the checker with a render mode."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import tether_env  # noqa: F401
from tether_env.cli.main import main
from tether_env.envs.floater_env import TetheredFloaterEnv, TetheredFloaterVectorEnv

SEA = {"kind": "regular", "omega": 9.3, "amplitude": 0.0344}


def test_frames_are_changing_uint8_images():
    env = TetheredFloaterEnv(render_mode="rgb_array", floater="spm", control="damper_tensioner",
                             episode_duration=3.0)
    env.reset(seed=0, options={"sea": SEA})
    first = env.render()
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3
    for _ in range(20):
        env.step(np.array([0.5, -0.5]))
    later = env.render()
    assert later.shape == first.shape
    assert np.mean(np.any(first != later, axis=2)) > 0.001  # the sea and the floater moved
    env.close()


def test_vector_env_renders_its_first_members_side_by_side():
    vec = TetheredFloaterVectorEnv(6, render_mode="rgb_array", floater="tlspar",
                                   control="damper", episode_duration=1.0)
    vec.reset(seed=0)
    frame = vec.render()
    one = TetheredFloaterEnv(render_mode="rgb_array", floater="tlspar", control="damper",
                             episode_duration=1.0)
    one.reset(seed=0)
    single = one.render()
    assert frame.shape == (single.shape[0], 4 * single.shape[1], 3)
    np.testing.assert_array_equal(frame[:, :single.shape[1]], single)


def test_render_without_a_mode_warns_and_a_bad_mode_is_refused():
    env = TetheredFloaterEnv(floater="spm", episode_duration=1.0)
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.render() is None
    with pytest.raises(ValueError, match="render_mode"):
        TetheredFloaterEnv(render_mode="ascii", floater="spm")


def test_checker_passes_with_a_render_mode_and_no_warnings():
    from gymnasium.utils.env_checker import check_env

    env = gym.make("SPMTensioner-v1", render_mode="rgb_array", episode_duration=1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)


def test_record_video_writes_a_file(tmp_path):
    pytest.importorskip("moviepy")
    env = gym.make("SPMDamper-v1", render_mode="rgb_array", episode_duration=1.0)
    env = gym.wrappers.RecordVideo(env, str(tmp_path / "videos"), episode_trigger=lambda k: True,
                                   disable_logger=True)
    env.reset(seed=0)
    done = False
    while not done:
        _, _, term, trunc, _ = env.step(env.action_space.sample())
        done = term or trunc
    env.close()
    videos = list((tmp_path / "videos").glob("*.mp4"))
    assert videos and videos[0].stat().st_size > 1000


def test_render_command_writes_a_gif(tmp_path, capsys):
    from PIL import Image

    out = tmp_path / "clip.gif"
    code = main(["render", "SPMDamper-v1", "--out", str(out), "--duration", "1",
                 "--options", '{"sea": {"kind": "regular", "omega": 9.3, "amplitude": 0.03}}',
                 "--json"])
    assert code == 0 and out.is_file()
    with Image.open(out) as im:
        assert im.n_frames == 21
    assert main(["render", "SPMDamper-v1", "--out", str(tmp_path / "x.gif"), "--options",
                 "{bad"]) == 2
    assert main(["render", "Nope-v1", "--out", str(tmp_path / "x.gif")]) == 2
    assert "Nope-v1" in capsys.readouterr().err


def test_human_mode_comes_through_human_rendering(monkeypatch):
    pytest.importorskip("pygame")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = gym.make("TLSPARDamper-v1", render_mode="human", episode_duration=0.2)
    assert isinstance(env, gym.wrappers.HumanRendering)
    env.reset(seed=0)
    env.step(np.zeros(1, np.float32))
    env.close()
