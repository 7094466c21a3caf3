"""The peer of `cargo bench --bench game`: the same 3-D game (target velocity |v| <= Vt from
the same headings plus standing still, observer rate in [w-(v, phi), w+(v, phi)]) on the same
grid, solved with hj_reachability (WENO5, TVD-RK3, Lax-Friedrichs) for a slice of the same
horizon. Prints one JSON line: seconds, simulated horizon, peak RSS.

Usage: python hj_game.py VT VO LSS HALF NODES ANGLES HEADINGS GOAL_RAD HORIZON
(install: pip install hj-reachability into a venv of your own; vigil never ships it).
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
goal, horizon = map(float, sys.argv[8:10])

alphas = jnp.concatenate([jnp.linspace(0.0, 2 * np.pi, headings, endpoint=False)])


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
pos = jnp.linalg.norm(grid.states[..., :2], axis=-1)
in_arc = jnp.abs(jnp.angle(jnp.exp(1j * (grid.states[..., 2] - goal)))) < 0.5 * (2 * np.pi / angles)
target = jnp.where(in_arc, 1e3, pos)
settings = hj.SolverSettings.with_accuracy(
    "very_high", value_postprocessor=lambda t, v: jnp.minimum(v, target)
)
dynamics = Game()
# Compile on a tiny horizon, then time the real one.
hj.step(settings, dynamics, grid, 0.0, target, -1e-6, progress_bar=False).block_until_ready()
start = time.perf_counter()
values = hj.step(settings, dynamics, grid, 0.0, target, -horizon, progress_bar=False)
values.block_until_ready()
seconds = time.perf_counter() - start
print(json.dumps({
    "seconds": seconds,
    "horizon": horizon,
    "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    "devices": str(jax.devices()),
}))
