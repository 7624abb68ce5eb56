"""Test-wide settings: pygame runs headless, and hypothesis is deterministic and patient."""

import atexit
import os
import shutil
import tempfile

# Set before anything imports pygame, so no test needs a display or a sound card.
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
# The solver's Python attempts, in this process and the command lines tests start, unless the
# environment says otherwise (ROBOPOSE_SOLVER=compiled runs every test on the compiled ones);
# tests/solver runs its tests both ways.
os.environ.setdefault("ROBOPOSE_SOLVER", "python")
# The editor keeps a recent-files list in the user's settings folder: tests get their own.
os.environ["XDG_CONFIG_HOME"] = tempfile.mkdtemp(prefix="robopose-test-config-")

from hypothesis import HealthCheck, Phase, settings

atexit.register(shutil.rmtree, os.environ["XDG_CONFIG_HOME"], ignore_errors=True)

# No per-example deadline: the machine is shared and timing is measured in benchmarks/.
# No explain phase: it traces every line of a failing example again, which on a run through the
# simulated bus takes minutes; the shrunk example and its traceback say enough.
settings.register_profile(
    "robopose",
    deadline=None,
    derandomize=True,
    max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
    phases=(Phase.explicit, Phase.reuse, Phase.generate, Phase.shrink),
)
settings.load_profile("robopose")
