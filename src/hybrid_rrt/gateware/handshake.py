"""The start/busy/done handshake of the core's multi-cycle units.

A unit that does one operation at a time and takes several cycles for it (the
:class:`~.serial_mul.SerialMultiplier` of the sampler and the extender, the
:class:`~.cordic.CordicUnit`, the :class:`~.extend.Extender`, the
:class:`~.collision.CollisionChecker`) has a member ``op: In(Handshake.Signature())``.
:class:`Handshake.Signature` is seen from the requester (``start`` out, ``busy`` and ``done``
in), so the unit's member is its flipped form, as for a :class:`~.cordic_port.CordicPort`.

The protocol:

* ``start`` is a pulse: high for one cycle, in a cycle the unit is idle (``busy`` low; a unit
  may add a condition of its own, such as the extender's ``ready``). A ``start`` while ``busy``
  is ignored.
* ``busy`` is high while the operation runs: from the cycle after the ``start`` until ``done``
  rises.
* ``done`` is registered: it falls the cycle after a ``start``, rises as ``busy`` falls (the
  operation is complete) and stays high until the next ``start``. So in the cycle of a ``start``
  ``done`` still shows the *previous* operation: a requester waits for
  :meth:`Handshake.finished` (``done & ~start``), not for ``done``.
* The unit's operands (its other inputs) must be held from the ``start`` until ``done``
  unless the unit says it latches them; its results are valid while ``done`` is high.
"""

from __future__ import annotations

from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

__all__ = ["Handshake"]


class Handshake:
    """The start/busy/done handshake (see the module docstring)."""

    class Signature(wiring.Signature):
        """A start/busy/done handshake, seen from the requester: ``start`` out, ``busy`` and
        ``done`` in. It has no parameters: every handshake is the same three bits."""

        def __init__(self) -> None:
            super().__init__({"start": Out(1), "busy": In(1), "done": In(1)})

        def __eq__(self, other):
            return type(other) is type(self)

        def __hash__(self):
            return hash(type(self))

        def __repr__(self):
            return "Handshake.Signature()"

    @staticmethod
    def finished(port):
        """``done & ~start`` of a handshake interface ``port`` (either side): the operation
        started last is complete (in a ``start`` cycle ``done`` is the previous one's)."""
        return port.done & ~port.start
