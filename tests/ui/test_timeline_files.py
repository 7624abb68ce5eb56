"""Animation files from the timeline panel: open, save (atomic), save-as, recent, prompts."""

from dataclasses import replace
from pathlib import Path

import pytest

from robopose.config.animation_file import load_animation
from robopose.config.animation_save import save_animation
from robopose.ui import effects as fx
from robopose.ui.runner import Runner
from robopose.ui.spine import apply
from robopose.ui.state import initial_state
from robopose.ui.timeline import edit as te
from robopose.ui.timeline import files as tf
from robopose.ui.timeline.state import TimelineQuestion, initial_timeline

from .timeline_support import OMX_FILE, omx_arm


class Storage:
    def load_animation(self, path, arm):
        return load_animation(path, arm)

    def save_animation(self, animation, path):
        return save_animation(animation, path)


@pytest.fixture
def ts(tmp_path):
    state = initial_timeline(omx_arm(), arm_file=OMX_FILE, recent_file=tmp_path / "recent.txt")
    state = te.apply_timeline(state, te.AddKey(omx_arm().named_pose("home")))
    state = replace(state, playhead=1.0)
    return te.apply_timeline(state, te.AddKey(omx_arm().named_pose("rest")))


def run(ts, command):
    """``command`` applied to an editor showing ``ts``, its file work carried out."""
    state = replace(initial_state(omx_arm()), timeline=ts)
    return Runner(animations=Storage()).carry_out(apply(state, command)).timeline


def test_save_as_writes_a_file_that_names_the_arm_relative_to_it(ts, tmp_path):
    (tmp_path / "moves").mkdir()
    out = run(ts, tf.SaveAnimationAs(tmp_path / "moves" / "wave"))
    assert not out.dirty
    assert "failed" not in out.message, out.message
    written = tmp_path / "moves" / "wave.yaml"
    assert out.path == written
    back = load_animation(written)
    assert back.timeline == out.animation.timeline
    assert (written.parent / back.arm_path).resolve() == OMX_FILE.resolve()
    assert out.recent[0] == written.resolve() or out.recent[0] == written
    assert tf.read_recent(tmp_path / "recent.txt") == out.recent


def test_save_without_a_file_asks_for_save_as(ts):
    out = te.apply_timeline(ts, tf.SaveAnimation())
    assert not out.effects and "save as" in out.message


def test_save_then_open_round_trip_and_recent(ts, tmp_path):
    (tmp_path / "moves").mkdir()
    saved = run(ts, tf.SaveAnimationAs(tmp_path / "moves" / "a.yaml"))
    fresh = run(saved, tf.NewAnimation())
    assert len(fresh.timeline) == 0 and fresh.path is None
    opened = run(fresh, tf.OpenRecent(0))
    assert opened.animation.timeline == saved.animation.timeline and not opened.dirty
    assert opened.undo == ()


def test_unsaved_changes_prompt_before_open(ts, tmp_path):
    saved = run(ts, tf.SaveAnimationAs(tmp_path / "a.yaml"))
    edited = te.apply_timeline(saved, te.DeleteKey(0))
    asked = te.apply_timeline(edited, tf.OpenFile(tmp_path / "a.yaml"))
    assert asked.question is TimelineQuestion.DISCARD_FOR_OPEN and not asked.effects
    kept = run(asked, tf.TimelineAnswer(False))
    assert kept.animation == edited.animation and kept.question is None
    replaced = run(asked, tf.TimelineAnswer(True))
    assert replaced.animation == saved.animation and not replaced.dirty


def test_a_bad_file_becomes_a_message(ts, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\narm: x.yaml\nkeyframes:\n  - {time: 0, pose: {nope: 1}}\n")
    out = run(replace(ts, saved=ts.animation), tf.OpenFile(bad))
    assert "open failed" in out.message and "nope" in out.message
    assert out.animation == ts.animation


def test_save_into_a_missing_folder_makes_no_folders(ts, tmp_path):
    out = run(ts, tf.SaveAnimationAs(tmp_path / "typo.yaml" / "a.yaml"))
    assert "save failed" in out.message and "no folder" in out.message and out.dirty
    assert not (tmp_path / "typo.yaml").exists()


def test_a_failed_save_is_reported_and_keeps_the_changes(ts, tmp_path):
    (tmp_path / "taken.yaml").mkdir()  # a folder where the file should go
    out = run(ts, tf.SaveAnimationAs(tmp_path / "taken.yaml"))
    assert "save failed" in out.message and out.dirty
    assert list(tmp_path.glob(".taken.yaml.*")) == []  # no temporary file left behind


def test_recent_list_is_most_recent_first_without_duplicates(tmp_path):
    recent = ()
    for name in ("a", "b", "a", "c"):
        recent = tf.pushed(recent, tmp_path / f"{name}.yaml")
    assert [p.stem for p in recent] == ["c", "a", "b"]
    many = ()
    for k in range(20):
        many = tf.pushed(many, Path(f"/x/{k}.yaml"))
    assert len(many) == tf.RECENT_LIMIT


def test_recent_file_lives_under_the_config_dir(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    assert tf.recent_path() == tmp_path / "robopose" / tf.RECENT_NAME
    assert tf.read_recent(tf.recent_path()) == ()


def test_render_asks_the_app_for_a_render_job(ts, tmp_path):
    out = te.apply_timeline(ts, tf.RenderFrames(tmp_path / "frames"))
    assert [type(e) for e in out.effects] == [fx.RenderAnimation]
    progress = te.apply_timeline(out, tf.RenderProgress(3, 10))
    assert progress.render_progress == (3, 10)
    assert te.apply_timeline(progress, tf.RenderProgress(10, 10)).render_progress is None


def test_a_recent_list_that_is_no_regular_file_reads_as_empty(tmp_path):
    import os

    fifo = tmp_path / "recent"
    os.mkfifo(fifo)  # opening it for reading would block forever
    assert tf.read_recent(fifo) == ()
    assert tf.read_recent(tmp_path) == ()
