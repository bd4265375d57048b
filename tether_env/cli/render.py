"""`tether-env render`: a clip of one episode of an environment, under a constant action."""

from __future__ import annotations

import json

import numpy as np

from tether_env.cli.common import add_json_flag, count, emit, positive
from tether_env.errors import TetherEnvError

MAX_FRAMES = 20_000


def register(sub) -> None:
    p = sub.add_parser("render", help="write a GIF or MP4 clip of one episode",
                       description="Renders the side view (free surface, floater, tether "
                                   "coloured by tension, actuators, caption) of one seeded "
                                   "episode of ENV_ID at every control step.")
    p.add_argument("env_id", metavar="ENV_ID", help="e.g. SPMDamper-v1 (see tether-env envs)")
    p.add_argument("--out", required=True, metavar="FILE", help="clip file, .gif or .mp4 "
                   "(mp4 needs the [video] extra)")
    p.add_argument("--seed", type=count("--seed", 0), default=0, metavar="N")
    p.add_argument("--duration", type=positive("--duration"), default=20.0, metavar="S",
                   help="simulated seconds (default 20)")
    p.add_argument("--options", metavar="JSON", default=None,
                   help='reset options as JSON, e.g. \'{"sea": {"kind": "regular", "omega": '
                        '9.6, "amplitude": 0.03}, "pretension": 1.4}\'')
    p.add_argument("--action", type=float, nargs="+", metavar="A", default=None,
                   help="constant action in [-1, 1] per actuator (default passive: damper "
                        "off, ram at zero stroke)")
    p.add_argument("--every", type=count("--every"), default=1, metavar="K",
                   help="draw every K-th control step (default 1)")
    add_json_flag(p)
    p.set_defaults(func=run)


def _options(text: str | None):
    if text is None:
        return None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise TetherEnvError(f"--options is not valid JSON ({exc})") from None


def run(args) -> None:
    import gymnasium as gym

    from tether_env.envs.registration import ENVS
    from tether_env.envs.video import write_clip

    if args.out.lower().endswith(".mp4"):
        from tether_env.extras import require

        require("moviepy", "video", "tether-env render to .mp4")
    name = args.env_id.removeprefix("tether_env:")
    if name not in ENVS:
        raise TetherEnvError(f"unknown environment {args.env_id!r}; the ids are "
                             f"{', '.join(ENVS)}")
    try:
        env = gym.make(name, render_mode="rgb_array", episode_duration=args.duration)
        steps = env.unwrapped.settings.max_steps
        if steps // args.every > MAX_FRAMES:
            raise TetherEnvError(f"{steps // args.every} frames: at most {MAX_FRAMES} "
                                 f"(shorten --duration or raise --every)")
        obs, _ = env.reset(seed=args.seed, options=_options(args.options))
        action = _action(env, args.action)
        frames = [env.render()]
        metrics = None
        for k in range(1, steps + 1):
            _, _, terminated, truncated, info = env.step(action)
            if k % args.every == 0:
                frames.append(env.render())
            metrics = info["episode_metrics"]
            if terminated or truncated:
                break
    except ValueError as exc:  # bad options or settings: named by the env's own checks
        raise TetherEnvError(str(exc)) from None
    fps = env.metadata["render_fps"] / args.every
    path = write_clip(frames, args.out, fps)
    env.close()
    emit(args, {"file": str(path), "frames": len(frames), "fps": fps,
                "episode_metrics": metrics, "units": {"fps": "frames per s"}},
         f"wrote {path}: {len(frames)} frames at {fps:g} fps")


def _action(env, values):
    from tether_env.envs.core import check_actions

    batch = env.unwrapped._batch
    if values is None:
        return np.array([-1.0 if a == "damper" else 0.0 for a in batch.actuators], np.float32)
    try:
        return check_actions(np.array(values, float), env.action_space.shape).astype(np.float32)
    except ValueError as exc:
        raise TetherEnvError(f"--action: {exc} (actuators: {', '.join(batch.actuators)})") \
            from None
