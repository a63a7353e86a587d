"""What a run reports while it goes: a live bar on a terminal, plain lines in a file or pipe.

``Progress.open(stream, ...)`` picks the form by ``stream.isatty()``:

- a terminal: a tqdm bar (redrawn in place) with step, dt and its limiter, particle-updates
  per second and the energy error;
- anything else (a batch job's log, ``detsph run p1 > log 2>&1``): one plain line each time
  the problem time passes another 5 % of the end time, or 30 s of wall time after the last
  line, whichever comes first, and never a carriage return::

      step 1200  t 1.5/3 us (50%)  dt 0.00125 us (cfl)  ETA 0:00:12  3.1e+06 pu/s  dE +1.2e-05

Both end with one summary line from :meth:`Progress.close`::

      done: 2400 steps to t 3 us  wall 24.3 s  3.1e+06 pu/s  dE +2.0e-05  status finished

The reporter only reads what the run loop hands it (numbers, and the energy error as a function
it calls when a line is due), so it never changes the physics; the wall clock and the stream are
injectable for tests.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from typing import TextIO

from tqdm import tqdm

#: a plain line each time the problem time passes another FRACTION of the end time ...
FRACTION = 0.05
#: ... or this many wall-clock seconds after the previous line, whichever comes first
WALL_S = 30.0
#: a terminal bar is redrawn at most this often (s)
BAR_S = 0.5


def _eta(seconds: float) -> str:
    if not math.isfinite(seconds) or seconds < 0:
        return "?"
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


class Progress:
    """Reports a run's progress on ``stream``; the base class is silent (``progress=False``).

    ``t_end`` is the problem's end time, ``t0`` and ``step0`` where this leg of the run starts
    (later than 0 after a restart), ``particles`` the particle count (for the update rate),
    ``wall_before`` the wall time of earlier legs (for the summary), ``clock`` the wall clock.
    """

    def __init__(self, t_end: float, t0: float = 0.0, step0: int = 0, particles: int = 0,
                 stream: TextIO | None = None, clock: Callable[[], float] = time.perf_counter,
                 wall_before: float = 0.0):
        self.t_end, self.t0, self.step0 = float(t_end), float(t0), int(step0)
        self.particles, self.wall_before = int(particles), float(wall_before)
        self.stream = stream if stream is not None else sys.stderr
        self.clock = clock
        self.start = clock()

    @staticmethod
    def open(stream: TextIO | None = None, **kw) -> Progress:
        """A :class:`BarProgress` on a terminal, else a :class:`LineProgress`."""
        stream = stream if stream is not None else sys.stderr
        isatty = getattr(stream, "isatty", None)
        tty = bool(isatty()) if callable(isatty) else False
        return (BarProgress if tty else LineProgress)(stream=stream, **kw)

    # ----------------------------------------------------------------- what a line says
    def rate(self, step: int, now: float) -> float:
        """Particle-updates per second in this leg."""
        return self.particles * (step - self.step0) / max(now - self.start, 1e-9)

    def eta(self, t: float, now: float) -> float:
        """Wall seconds left at this leg's mean pace in problem time (inf before any)."""
        done = t - self.t0
        return (now - self.start) * (self.t_end - t) / done if done > 0 else math.inf

    def fields(self, step: int, t: float, dt: float, limiter: str, energy_error: float,
               now: float) -> str:
        """The fields after the time: dt and its limiter, ETA, rate, energy error."""
        return (f"dt {dt:.3g} us ({limiter})  ETA {_eta(self.eta(t, now))}  "
                f"{self.rate(step, now):.3g} pu/s  dE {energy_error:+.2e}")

    # ----------------------------------------------------------------- the interface
    def update(self, step: int, t: float, dt: float, limiter: str,
               energy_error: Callable[[], float]) -> None:
        """After every step: the step count, the time, the step's dt and its limiter;
        ``energy_error()`` is called only when something is shown."""

    def close(self, step: int, t: float, energy_error: float, status: str) -> None:
        """At the end of the run (also after a failure)."""

    def summary(self, step: int, t: float, energy_error: float, status: str) -> str:
        """The final line: steps, time reached, wall time, rate, energy error, status."""
        now = self.clock()
        return (f"done: {step} steps to t {t:.6g} us  "
                f"wall {self.wall_before + now - self.start:.1f} s  "
                f"{self.rate(step, now):.3g} pu/s  dE {energy_error:+.2e}  status {status}")


class LineProgress(Progress):
    """Plain lines for a file or a pipe: every 5 % of the end time or every 30 s of wall time,
    whichever comes first, and the summary at the end."""

    def __init__(self, *args, fraction: float = FRACTION, wall_s: float = WALL_S, **kw):
        super().__init__(*args, **kw)
        self.fraction, self.wall_s = fraction, wall_s
        self.last = self.start
        self.next_mark = self._mark_after(self.t0)

    def _mark_after(self, t: float) -> int:
        """The number of the first 5 % mark above t (marks are k * fraction * t_end)."""
        if self.t_end <= 0:
            return 1
        return math.floor(t / (self.fraction * self.t_end) + 1e-9) + 1

    def update(self, step, t, dt, limiter, energy_error) -> None:
        now = self.clock()
        mark = self.next_mark * self.fraction * self.t_end
        if t < mark * (1 - 1e-12) and now - self.last < self.wall_s:
            return
        self.last = now
        self.next_mark = self._mark_after(t)
        pct = 100 * t / self.t_end if self.t_end > 0 else 100.0
        self.stream.write(f"step {step}  t {t:.6g}/{self.t_end:.6g} us ({pct:.0f}%)  "
                          f"{self.fields(step, t, dt, limiter, energy_error(), now)}\n")
        self.stream.flush()

    def close(self, step, t, energy_error, status) -> None:
        self.stream.write(self.summary(step, t, energy_error, status) + "\n")
        self.stream.flush()


class BarProgress(Progress):
    """A tqdm bar for a terminal (redrawn at most every 0.5 s), then the summary line."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.bar = tqdm(total=self.t_end, initial=self.t0, unit="us", file=self.stream,
                        mininterval=BAR_S, bar_format="{l_bar}{bar:20}| {n:.4g}/{total:.4g} us "
                        "[{elapsed}<{remaining}] {postfix}")
        self.last = -math.inf

    def update(self, step, t, dt, limiter, energy_error) -> None:
        now = self.clock()
        if now - self.last < BAR_S:
            return
        self.last = now
        self.bar.n = min(t, self.t_end)
        self.bar.set_postfix_str(f"step {step} dt {dt:.3g} ({limiter}) "
                                 f"{self.rate(step, now):.3g} pu/s dE {energy_error():+.2e}",
                                 refresh=True)

    def close(self, step, t, energy_error, status) -> None:
        self.bar.n = min(t, self.t_end)
        self.bar.close()
        self.stream.write(self.summary(step, t, energy_error, status) + "\n")
        self.stream.flush()
