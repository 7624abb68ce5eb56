"""The pygame side of robopose: drawing an arm through a camera, headless rendering, the editor.

Only this package imports pygame. ``camera``, ``geometry``, ``style``, ``state`` and ``commands``
are plain numpy/Python; ``primitives``, ``draw``, ``render``, ``view``, ``input`` and ``app`` need
pygame. Nothing is imported here, so ``import robopose.ui.draw.camera`` stays light.
"""
