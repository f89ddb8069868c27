"""Fast-forward: when a run switches to implicit steps, and the control of each step.

Between avalanches at low flux the hopper is nearly still, and explicit
steps are capped by the stability limit of the contact modes whatever the
motion.  Backward-Euler steps (implicit.py) are not; this module decides
when to take them and how long each is:

- entry: no droplet faster than ``fastforward.v_enter`` (at fixed g also
  than ``v_enter_g`` x g: a hopper whose fastest droplet is near g is
  flowing slowly, not creeping to a clog) and no exit, for ``quiet_time``
  (times a back-off that doubles on each hand-back);
- length: whole chunks of the run's grid, capped by ``max_jump``, by the
  rise ``dg`` of g under compliance, by the next snapshot or max_time, and
  by the error control (scale by 0.9 sqrt(xtol / error), at most doubling;
  shortened to resolve a growing mode, see implicit.GROWTH_LIMIT);
- hand-back to the explicit dynamics when a step shorter than
  ``min_jump`` (or one chunk) is all the control allows.

An accepted step's samples are interpolated on the run's sample grid
(implicit.interpolate_samples), its snapshot taken if one falls on its
end, and at fixed g the clog rule applied to its end state.  The state here
(active, scale, quiet_start, backoff, stats) is checkpointed with the run.
"""

from __future__ import annotations

import math

from . import implicit
from .driving import D_AEX0

STATE_FIELDS = ("active", "scale", "quiet_start", "backoff", "stats")
MAX_BACKOFF = 64  # the quiet_time multiplier stops doubling here
MAX_GROWTH = 2.0  # a step at most doubles the next one
SAFETY = 0.9  # of the step the error estimate or the growth rate allows
MIN_SHRINK = 0.1  # a rejected step shrinks by at most this factor
NO_SOLUTION_SHRINK = 0.25  # next try after a step with no solution (an exit, too far for the list)


class FastForward:
    """The fast-forward control of one run (``enabled`` from ``fastforward.enabled``)."""

    def __init__(self, p):
        self.p = p
        self.enabled = p.fastforward.enabled
        self.active = False
        self.scale = math.inf  # longest jump allowed now (shortened on each rejection)
        self.quiet_start = 0.0  # since when the hopper has been quiescent (at chunk boundaries)
        self.backoff = 1  # quiet_time multiplier: doubles on each hand-back until a jump or an exit succeeds
        self.stats = {"jumps": 0, "rejected": 0, "handbacks": 0, "jumped_time": 0.0, "evaluations": 0}

    def state(self) -> dict:
        return {k: getattr(self, k) for k in STATE_FIELDS}

    def restore(self, st: dict):
        for k in STATE_FIELDS:
            setattr(self, k, st[k])

    def on_exit(self):
        self.backoff = 1

    def check_quiescent(self, run):
        """Start jumping once no droplet has moved faster than v_enter, nor exited, for quiet_time."""
        e, ff = run.e, self.p.fastforward
        v_enter = min(ff.v_enter, ff.v_enter_g * self.p.driving.g) if run.fixed else ff.v_enter
        if e.hopper_speed() >= v_enter:
            self.quiet_start = e.time
        elif e.n and e.time - max(self.quiet_start, run.last_event) >= ff.quiet_time * self.backoff:
            self.active = True
            self.scale = math.inf

    def _steps(self, run, a_exc0: float) -> int:
        """The next step's length in explicit steps: whole chunks, ending at most at the next stop."""
        p, ff, e = self.p, self.p.fastforward, run.e
        # at fixed g nothing rises while the hopper is stuck: only max_jump and the error control cap a step
        cap = ff.max_jump if run.fixed else implicit.jump_time(ff, p.driving.rate, p.driving.stiffness, p.a0, a_exc0)
        T = min(cap, self.scale)
        # whole chunks, so the run's chunk, sample and clog grid stays aligned
        m = max(1, int(T / e.dt) // run.chunk) * run.chunk
        later = run.stops_after(e.step)
        return min(m, min(later) - e.step) if later else m

    def _reject(self, run, code, err, growth, m, xtol):
        """Shorten the next try: to what the error allows (too inaccurate), to resolve a growing
        mode (unstable), or by a quarter (no solution); below min_jump hand back to the dynamics."""
        e, ff = run.e, self.p.fastforward
        h = m * e.dt
        self.stats["rejected"] += 1
        if growth is not None:
            shrink = max(MIN_SHRINK, SAFETY * implicit.GROWTH_LIMIT / (h * growth))
        elif code == implicit.BE_CONVERGED:
            shrink = max(MIN_SHRINK, SAFETY * math.sqrt(xtol / err))
        else:
            shrink = NO_SOLUTION_SHRINK
        self.scale = shrink * m * e.dt
        # hand back below min_jump, or below one chunk (steps are whole chunks: a shorter
        # try is not possible, and the same rejection would repeat for ever)
        if self.scale < max(ff.min_jump, run.chunk * e.dt):
            self.active = False
            self.stats["handbacks"] += 1
            # the dynamics gets quiet_time (doubling while tries keep failing) before the next try
            self.quiet_start = e.time
            self.backoff = min(2 * self.backoff, MAX_BACKOFF)

    def jump(self, run):
        """One implicit step, or its rejection (shorter next try; below min_jump back to the dynamics)."""
        e, p, ff = run.e, self.p, self.p.fastforward
        s0, t0 = e.step, e.time
        _, a_exc0, a_out0 = e.driving()
        m = self._steps(run, a_exc0)
        phi_depth = p.run.phi_depth * p.diameter
        phi0 = e.exit_area_fraction(phi_depth)
        code, err, out = e.implicit_step(m, ff)
        self.stats["evaluations"] += int(out[1])
        xtol = ff.xtol * p.droplets.radius_mean
        h = m * e.dt
        growth = out[2]
        unstable = (code == implicit.BE_CONVERGED and h * growth > implicit.GROWTH_LIMIT
                    or code == implicit.BE_INDEFINITE and 0.0 < growth < math.inf)
        if code != implicit.BE_CONVERGED or err > xtol or unstable:
            self._reject(run, code, err, growth if unstable else None, m, xtol)
            return
        e.accept_implicit(m)
        grow_cap = SAFETY * implicit.GROWTH_LIMIT / (h * growth) if growth > 0 else MAX_GROWTH
        self.scale = h * min(MAX_GROWTH, grow_cap, SAFETY * math.sqrt(xtol / err) if err > 0 else MAX_GROWTH)
        self.backoff = 1
        self.stats["jumps"] += 1
        self.stats["jumped_time"] += m * e.dt
        _, _, a_out1 = e.driving()
        phi1 = e.exit_area_fraction(phi_depth)
        ks = range((s0 // run.sample_every + 1) * run.sample_every, s0 + m + 1, run.sample_every)
        if len(ks):
            times = [k * e.dt for k in ks]
            g, a_exc, a_out, phi = implicit.interpolate_samples(
                t0, e.time, a_out0, a_out1, phi0, phi1, times, p.driving.rate, p.driving.stiffness, p.a0,
                e.drive[D_AEX0], fixed_g=p.driving.g if run.fixed else None)
            run.rec.add_samples(times, g, a_exc, a_out, phi)
        if e.step in run.snap_steps:
            run.snapshot()
        if run.fixed and e.n:
            # the clog rule on the jump's end state (speeds: the step's mean velocities, which bound
            # a decaying creep's final speed from above); a clog's arch goes back to the dynamics
            if run.check_clog():
                self.active = False
                self.quiet_start = e.time
