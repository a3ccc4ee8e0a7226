"""Cohesion policies written in Python.

A policy decides, at each of a robot's target decisions, whether the cohesion term applies and with
which coefficient (the candidate cell d metres from the centroid of the other robots loses
``coefficient * d**3`` points). mcswarm asks it 15 000 to 30 000 times in a 1200 s run of 10 robots.

Any object with a ``weight(ctx)`` method, or any callable ``f(ctx)``, is a policy; subclassing
:class:`CohesionPolicy` only documents the intent. ``ctx`` is a :class:`mcswarm.CohesionContext`:

    ctx.robot        the deciding robot's id
    ctx.tick         the tick (10 ms; the first is 1)
    ctx.criticality  its MAC's level after this tick's act: mcswarm.LO (0) or mcswarm.HI (1)
    ctx.last_hi      the last tick it saw its MAC in HI, None if never
    ctx.counters     its MAC's cumulative MacCounters (payload_frames_sent, retransmissions, ...)
    ctx.pose         (x, y, yaw)
    ctx.known        [(id, (cx, cy) current cell, (cx, cy) target cell)] of the robots it has heard of

``weight`` returns the coefficient in points per m^3 (a finite real number) or None for "no
cohesion term". One policy object serves every robot of a run and is shared by copies of a
Simulation; a policy that keeps state (per robot, say) should be passed as its class, so that each
run makes its own instance.
"""

from __future__ import annotations

from typing import Optional


class CohesionPolicy:
    """Base class of Python cohesion policies: set ``name`` and override :meth:`weight`."""

    #: The name runs are recorded under (default: the class name).
    name: Optional[str] = None

    def weight(self, ctx) -> Optional[float]:
        """The cohesion coefficient (points per m^3) for this decision, or None for none."""
        raise NotImplementedError(f"{type(self).__name__} must define weight(ctx)")

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.__dict__.get("name") is None:
            cls.name = cls.__name__
