"""Rendering the animation to PNG frames from the editor, step by step."""

from dataclasses import replace

import pygame

from robopose.ui.draw.render import RenderSettings
from robopose.ui.timeline import edit as te
from robopose.ui.timeline.render_job import RenderJob
from robopose.ui.timeline.state import initial_timeline

from .timeline_support import omx_arm


def test_render_job_writes_numbered_frames_with_progress(tmp_path):
    arm = omx_arm()
    ts = te.apply_timeline(initial_timeline(arm), te.AddKey(arm.named_pose("rest")))
    ts = te.apply_timeline(replace(ts, playhead=0.5), te.AddKey(arm.named_pose("home")))
    job = RenderJob(ts.animation, tmp_path / "frames", RenderSettings(fps=10, width=64, height=48))
    assert job.total == 6
    seen = []
    while not job.finished:
        seen.append(job.step(4))
    assert seen == [(4, 6), (6, 6)]
    files = sorted(p.name for p in (tmp_path / "frames").iterdir())
    assert files == [f"frame_{k:05d}.png" for k in range(6)]
    assert pygame.image.load(str(tmp_path / "frames" / files[-1])).get_size() == (64, 48)
