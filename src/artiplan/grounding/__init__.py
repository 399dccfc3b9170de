"""From a parsed task to a ground one: normalize → relaxed reachability → integer task.

:func:`artiplan.grounding.ground.ground` runs the passes; the result is a
:class:`artiplan.grounding.task.Task` (facts as integers, states as ``int`` bitsets).
"""
