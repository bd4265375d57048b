"""Clips of rendered episodes: GIF with Pillow (a core dependency through matplotlib), MP4
with MoviePy (the `[video]` extra, which Gymnasium's RecordVideo also needs)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tether_env.errors import TetherEnvError
from tether_env.extras import require
from tether_env.files import atomic_path

FORMATS = (".gif", ".mp4")


def write_clip(frames: list[np.ndarray], path: str | Path, fps: float) -> Path:
    """Write (H, W, 3) uint8 frames at `fps` frames per second to `path` (.gif or .mp4),
    atomically."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise TetherEnvError(f"--out {path}: a clip is .gif or .mp4, got {suffix or 'none'}")
    if path.is_dir():
        raise TetherEnvError(f"--out {path}: is a directory, expected a .gif or .mp4 file")
    if not frames:
        raise TetherEnvError("no frames to write")
    with atomic_path(path) as tmp:
        if suffix == ".gif":
            from PIL import Image

            images = [Image.fromarray(f) for f in frames]
            images[0].save(tmp, save_all=True, append_images=images[1:], loop=0,
                           duration=int(round(1000 / fps)))
        else:
            editor = require("moviepy", "video", "an .mp4 clip")
            clip = editor.ImageSequenceClip(list(frames), fps=fps)
            clip.write_videofile(str(tmp), codec="libx264", audio=False, logger=None)
    return path
