"""The peer of `cargo bench --bench game`: the same 3-D game as vigil's kernel (target velocity
|v| <= Vt from the same headings plus standing still, observer rate in [w-(v, phi), w+(v, phi)],
E at the origin, the rod's goal arc one phi cell wide), solved with hj_reachability (WENO5,
TVD-RK3, Lax-Friedrichs) to convergence, and L* read along the approach exactly as vigil reads
it (`Kernel::escape_distance`). Prints one JSON line: seconds, horizon, L*, peak RSS.

The value is the distance to E the target can force before the rod reaches the goal arc: after
every step V <- where(in_arc, BIG, min(V, |p|)), so a rod on the goal arc ends the game (the
arc is frozen) and anywhere else the target may stop at its closest approach. The horizon is
extended in chunks of a quarter of Lss/(Vo - Vt) until V no longer changes (sup-norm change
below 1e-4 over the states off the arc and inside the window's disc, and L* stable to 1e-5),
at most 40 chunks; each chunk is reported on stderr.

Usage: python hj_game.py VT VO LSS HALF NODES ANGLES HEADINGS THETA0_RAD GOAL_RAD
(install: pip install hj-reachability jax into a venv of your own; vigil never ships it).
"""
import json
import resource
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np
import hj_reachability as hj

vt, vo, lss, half = map(float, sys.argv[1:5])
nodes, angles, headings = map(int, sys.argv[5:8])
theta0, goal = map(float, sys.argv[8:10])
BIG = 1e3
TOL = 1e-4
MAX_CHUNKS = 40
CHUNK = 0.25 * lss / (vo - vt)

alphas = jnp.linspace(0.0, 2 * np.pi, headings, endpoint=False)


class Game(hj.dynamics.Dynamics):
    def __init__(self):
        box = hj.sets.Box(jnp.zeros(1), jnp.ones(1))
        super().__init__("max", "min", box, box)

    def __call__(self, state, control, disturbance, time):
        return jnp.zeros(3)

    def optimal_control_and_disturbance(self, state, time, grad_value):
        return jnp.zeros(1), jnp.zeros(1)

    def hamiltonian(self, state, time, value, grad_value):
        phi = state[2]
        vx = jnp.concatenate([vt * jnp.cos(alphas), jnp.zeros(1)])
        vy = jnp.concatenate([vt * jnp.sin(alphas), jnp.zeros(1)])
        speed = jnp.sqrt(vx**2 + vy**2)
        heading = jnp.arctan2(vy, vx)
        theta = phi + np.pi / 2 - heading
        root = jnp.sqrt(vo**2 - speed**2 * jnp.sin(theta) ** 2)
        plus = (root - speed * jnp.cos(theta)) / lss
        minus = -(root + speed * jnp.cos(theta)) / lss
        p = grad_value
        obs = jnp.maximum(p[2] * plus, p[2] * minus)
        return jnp.min(p[0] * vx + p[1] * vy + obs)

    def partial_max_magnitudes(self, state, time, value, grad_value_box):
        return jnp.array([vt, vt, (vo + vt) / lss])


grid = hj.Grid.from_lattice_parameters_and_boundary_conditions(
    hj.sets.Box(np.array([-half, -half, goal]), np.array([half, half, goal + 2 * np.pi])),
    (nodes, nodes, angles),
    periodic_dims=2,
)
cell = 2 * half / (nodes - 1)
pos = jnp.linalg.norm(grid.states[..., :2], axis=-1)
wrapped = jnp.angle(jnp.exp(1j * (grid.states[..., 2] - goal)))
in_arc = jnp.abs(wrapped) < 0.5 * (2 * np.pi / angles)
initial = jnp.where(in_arc, BIG, pos)
settings = hj.SolverSettings.with_accuracy(
    "very_high", value_postprocessor=lambda t, v: jnp.where(in_arc, BIG, jnp.minimum(v, pos))
)
dynamics = Game()


def value_at(values, d):
    """V at the target E - d*(0, 1), rod at theta0 (trilinear, as vigil's Kernel::value)."""
    return float(grid.interpolate(values, jnp.array([0.0, -d, theta0])))


def escape_distance(values):
    """L* as `Kernel::escape_distance` reads it: the last D with V below 3 cells, the secant
    over one cell just beyond it extrapolated to V = 0, repeated 3 cells beyond that."""
    level, step = 3 * cell, cell / 8
    samples = [(d, value_at(values, d)) for d in np.arange(1, int(half / step) + 1) * step]
    below = [i for i, s in enumerate(samples) if s[1] < level]
    if not below or below[-1] + 1 == len(samples):
        return None
    d = samples[below[-1] + 1][0]

    def secant(d):
        a, b = value_at(values, d), value_at(values, d + cell)
        slope = (b - a) / cell
        return d - a / slope if slope > 0 else None

    first = secant(d)
    if first is None:
        return None
    again = secant(min(first + 3 * cell, half - cell))
    return again if again is not None else first


# Compile on a tiny horizon, then time the real run.
hj.step(settings, dynamics, grid, 0.0, initial, -1e-6, progress_bar=False).block_until_ready()
start = time.perf_counter()
values, t, chunks, last = initial, 0.0, 0, None
finite = pos < half
while True:
    new = hj.step(settings, dynamics, grid, t, values, t - CHUNK, progress_bar=False)
    new.block_until_ready()
    change = float(jnp.max(jnp.where(finite & ~in_arc, jnp.abs(new - values), 0.0)))
    values, t, chunks = new, t - CHUNK, chunks + 1
    ell = escape_distance(values)
    stable = ell is not None and last is not None and abs(ell - last) <= 1e-5
    last = ell
    print(f"chunk {chunks}: horizon {-t:.3f}, change {change:.2e}, L* {ell}", file=sys.stderr)
    if (change < TOL and stable) or chunks >= MAX_CHUNKS:
        break
seconds = time.perf_counter() - start
print(json.dumps({
    "seconds": seconds,
    "horizon": -t,
    "chunks": chunks,
    "last_change": change,
    "escape_distance": last,
    "cell": cell,
    "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    "devices": str(jax.devices()),
}))
