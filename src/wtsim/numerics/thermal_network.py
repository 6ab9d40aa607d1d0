"""Generic lumped thermal RC network: builder and compiled step kernels (report 2.2
"heat transfer", 4.4), the library of every thermal network of the plant (the device
blocks' heat exchanger and radiator, :mod:`wtsim.devices`, and the thermal blocks of
:mod:`wtsim.dynamics.thermal`).

A device is broken into thermal storages (capacities C_i, homogeneous
temperatures theta_i) that exchange heat through linear conductances and are
charged by heat sources; flowing media carry heat with a capacity rate
W = rho c phi, and some conductances vary with an operating quantity (generator
air-gap ventilation G = K Omega, radiator G + K V_wind).  All such networks are
linear in the temperatures::

    C dtheta/dt = (a_0 + sum_k w_k a_k) theta + (b_0 + sum_k w_k b_k) v

with ``v`` the inputs (boundary temperatures and heat powers) and ``w`` the
coefficient inputs (capacity rates, speeds).  Outputs (heat released to the
surroundings, heat carried by a flow) are linear too:
``q = (c_0 + sum w_k c_k) theta + (d_0 + sum w_k d_k) v``.

Discretisation: exact zero-order hold over the block step h,
``theta+ = Phi theta + Gamma v`` with ``[Phi Gamma; 0 I] = expm([A B; 0 0] h)``
(A = C^-1 (a_0 + ...)), so a stiff network (small mesh, large conductances) is
stable and its steady state exact at any step.  Phi and Gamma are computed at
build time for the nominal coefficients and kept in a cache in the block state;
they are recomputed (numba Pade(6) scaling-and-squaring matrix exponential) only
when a coefficient input or the step changes (relative change > 1e-9).

:class:`ThermalNetwork` is the builder: name the nodes, inputs and coefficients,
add conductances, heat inputs, flows and outputs by name, then ``build()``.  The
module knows no device: blocks build their networks from their own derived
constants.

References: report sections 2.2 and 4.4; F.P. Incropera, D.P. DeWitt, "Fundamentals
of Heat and Mass Transfer", ch. 5 (lumped capacitance); C. Van Loan, "Computing
integrals involving the matrix exponential", IEEE TAC 23(3), 1978 (ZOH by the
augmented matrix); N.J. Higham, "The scaling and squaring method for the matrix
exponential revisited", SIAM J. Matrix Anal. Appl. 26(4), 2005.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numba import njit

from wtsim.numerics.linalg import expm

__all__ = ["BuiltNetwork", "ThermalNetwork", "network_state_size", "network_state_len", "network_discretise",
           "network_update", "network_outputs", "network_block_update", "HEADER"]

# --------------------------------------------------------------------------- packed network kernels

H_N, H_M, H_NF, H_NO, H_H = range(5)
HEADER = 5


@njit(cache=True)
def _offsets(p):
    n, m, nf, no = int(p[H_N]), int(p[H_M]), int(p[H_NF]), int(p[H_NO])
    o_a0 = HEADER
    o_b0 = o_a0 + n * n
    o_af = o_b0 + n * m
    o_bf = o_af + nf * n * n
    o_c0 = o_bf + nf * n * m
    o_d0 = o_c0 + no * n
    o_cf = o_d0 + no * m
    o_df = o_cf + nf * no * n
    return n, m, nf, no, o_a0, o_b0, o_af, o_bf, o_c0, o_d0, o_cf, o_df


def network_state_size(n: int, m: int, nf: int) -> int:
    """theta (n), cached coefficients (nf), cached step (1), Phi (n n), Gamma (n m)."""
    return n + nf + 1 + n * n + n * m


@njit(cache=True)
def network_discretise(x, h, w, p):
    """Recompute the cached (Phi, Gamma) in state ``x`` for step h and coefficients w."""
    n, m, nf, no, o_a0, o_b0, o_af, o_bf, o_c0, o_d0, o_cf, o_df = _offsets(p)
    big = np.zeros((n + m, n + m))
    for i in range(n):
        for j in range(n):
            v = p[o_a0 + i * n + j]
            for k in range(nf):
                v += w[k] * p[o_af + k * n * n + i * n + j]
            big[i, j] = v * h
        for j in range(m):
            v = p[o_b0 + i * m + j]
            for k in range(nf):
                v += w[k] * p[o_bf + k * n * m + i * m + j]
            big[i, n + j] = v * h
    e = expm(big)
    o = n + nf + 1
    for i in range(n):
        for j in range(n):
            x[o + i * n + j] = e[i, j]
    o2 = o + n * n
    for i in range(n):
        for j in range(m):
            x[o2 + i * m + j] = e[i, n + j]
    for k in range(nf):
        x[n + k] = w[k]
    x[n + nf] = h


@njit(cache=True)
def network_update(x, h, v, w, p):
    """Advance the temperatures in ``x[:n]`` by one exact ZOH step of length h."""
    n, m, nf = int(p[H_N]), int(p[H_M]), int(p[H_NF])
    stale = abs(x[n + nf] - h) > 1e-12 * h
    for k in range(nf):
        if abs(w[k] - x[n + k]) > 1e-9 * (abs(x[n + k]) + 1e-30):
            stale = True
    if stale:
        network_discretise(x, h, w, p)
    o = n + nf + 1
    o2 = o + n * n
    th = np.empty(n)
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc += x[o + i * n + j] * x[j]
        for j in range(m):
            acc += x[o2 + i * m + j] * v[j]
        th[i] = acc
    for i in range(n):
        x[i] = th[i]


@njit(cache=True)
def network_outputs(x, v, w, p, q):
    """Linear heat outputs q = (c0 + sum w c_k) theta + (d0 + sum w d_k) v."""
    n, m, nf, no, o_a0, o_b0, o_af, o_bf, o_c0, o_d0, o_cf, o_df = _offsets(p)
    for r in range(no):
        acc = 0.0
        for j in range(n):
            c = p[o_c0 + r * n + j]
            for k in range(nf):
                c += w[k] * p[o_cf + k * no * n + r * n + j]
            acc += c * x[j]
        for j in range(m):
            d = p[o_d0 + r * m + j]
            for k in range(nf):
                d += w[k] * p[o_df + k * no * m + r * m + j]
            acc += d * v[j]
        q[r] = acc


@njit(cache=True)
def network_state_len(p):
    n, m, nf = int(p[H_N]), int(p[H_M]), int(p[H_NF])
    return n + nf + 1 + n * n + n * m


@njit(cache=True)
def network_block_update(x, h, v, w, p):
    """Network step followed by its heat outputs at the end of the step, stored
    after the network state (so a thermal block's outputs are state only and it
    needs no direct feedthrough)."""
    ns = network_state_len(p)
    network_update(x, h, v, w, p)
    network_outputs(x, v, w, p, x[ns:ns + int(p[H_NO])])


# --------------------------------------------------------------------------- builder


@dataclass
class BuiltNetwork:
    """Matrices of a thermal network (SI: W/K, W, J/K)."""

    nodes: list[str]
    inputs: list[str]
    coefs: list[str]
    outputs: list[str]
    capacity: np.ndarray
    a0: np.ndarray
    b0: np.ndarray
    af: np.ndarray
    bf: np.ndarray
    c0: np.ndarray
    d0: np.ndarray
    cf: np.ndarray
    df: np.ndarray

    def matrices(self, w) -> tuple[np.ndarray, np.ndarray]:
        w = np.asarray(w, dtype=float)
        a = self.a0 + np.tensordot(w, self.af, 1) if self.coefs else self.a0.copy()
        b = self.b0 + np.tensordot(w, self.bf, 1) if self.coefs else self.b0.copy()
        return a / self.capacity[:, None], b / self.capacity[:, None]

    def steady_state(self, v, w) -> np.ndarray:
        """Temperatures with dtheta/dt = 0 for inputs v and coefficients w."""
        a, b = self.matrices(w)
        return np.linalg.solve(a, -b @ np.asarray(v, dtype=float))

    def heat_outputs(self, theta, v, w) -> np.ndarray:
        w = np.asarray(w, dtype=float)
        c = self.c0 + (np.tensordot(w, self.cf, 1) if self.coefs else 0.0)
        d = self.d0 + (np.tensordot(w, self.df, 1) if self.coefs else 0.0)
        return c @ np.asarray(theta, float) + d @ np.asarray(v, float)

    def time_constants(self, w) -> np.ndarray:
        a, _ = self.matrices(w)
        return np.sort(-1.0 / np.linalg.eigvals(a).real)

    def pack(self, h: float) -> np.ndarray:
        n, m, nf, no = len(self.nodes), len(self.inputs), len(self.coefs), len(self.outputs)
        cinv = 1.0 / self.capacity
        parts = [np.array([n, m, nf, no, h], dtype=float),
                 (self.a0 * cinv[:, None]).ravel(), (self.b0 * cinv[:, None]).ravel(),
                 (self.af * cinv[None, :, None]).ravel(), (self.bf * cinv[None, :, None]).ravel(),
                 self.c0.ravel(), self.d0.ravel(), self.cf.ravel(), self.df.ravel()]
        return np.concatenate(parts)

    def initial_state(self, theta0, h: float, w_nominal) -> np.ndarray:
        """State with the build-time discretisation for ``w_nominal`` and step h."""
        n, m, nf = len(self.nodes), len(self.inputs), len(self.coefs)
        x = np.zeros(network_state_size(n, m, nf))
        x[:n] = theta0
        a, b = self.matrices(w_nominal)
        big = np.zeros((n + m, n + m))
        big[:n, :n] = a * h
        big[:n, n:] = b * h
        e = scipy.linalg.expm(big)
        x[n:n + nf] = w_nominal
        x[n + nf] = h
        x[n + nf + 1:n + nf + 1 + n * n] = e[:n, :n].ravel()
        x[n + nf + 1 + n * n:] = e[:n, n:].ravel()
        return x


class ThermalNetwork:
    """Builder of a :class:`BuiltNetwork` by node, input and coefficient names.

    A *term* is a dict ``{name: factor}`` over node and input names (a linear
    combination of temperatures and heat inputs).  ``coef`` names a coefficient
    input that multiplies the term (None: constant).
    """

    def __init__(self, nodes, inputs, coefs=(), outputs=()):
        self.nodes, self.inputs, self.coefs, self.outputs = list(nodes), list(inputs), list(coefs), list(outputs)
        n, m, nf, no = len(self.nodes), len(self.inputs), len(self.coefs), len(self.outputs)
        self.capacity = np.full(n, np.nan)
        self.a0, self.b0 = np.zeros((n, n)), np.zeros((n, m))
        self.af, self.bf = np.zeros((nf, n, n)), np.zeros((nf, n, m))
        self.c0, self.d0 = np.zeros((no, n)), np.zeros((no, m))
        self.cf, self.df = np.zeros((nf, no, n)), np.zeros((nf, no, m))

    def _add(self, mats, row, term, coef):
        a0, b0, af, bf = mats
        for name, f in term.items():
            if name in self.nodes:
                j = self.nodes.index(name)
                (a0 if coef is None else af[self.coefs.index(coef)])[row, j] += f
            elif name in self.inputs:
                j = self.inputs.index(name)
                (b0 if coef is None else bf[self.coefs.index(coef)])[row, j] += f
            else:
                raise KeyError(f"unknown node or input {name!r}")

    def capacity_of(self, node: str, c_j_k: float) -> None:
        if not c_j_k > 0:
            raise ValueError(f"capacity of {node!r} must be > 0, got {c_j_k}")
        self.capacity[self.nodes.index(node)] = c_j_k

    def heat(self, node: str, term: dict, coef: str | None = None) -> None:
        """Add ``term`` [W] to the heat balance of ``node``."""
        self._add((self.a0, self.b0, self.af, self.bf), self.nodes.index(node), term, coef)

    def conductance(self, a: str, b: str, g: float, coef: str | None = None,
                    mean_a: str | None = None, mean_b: str | None = None) -> None:
        """Heat G (T_a - T_b) from a to b.  T_a is node/input ``a`` or, with
        ``mean_a``, the mean of ``a`` and ``mean_a`` (inlet/outlet average)."""
        if not g >= 0:
            raise ValueError(f"conductance {a}-{b} must be >= 0, got {g}")
        term: dict[str, float] = {}

        def put(name, f):
            term[name] = term.get(name, 0.0) + f
        if mean_a:
            put(a, 0.5 * g)
            put(mean_a, 0.5 * g)
        else:
            put(a, g)
        if mean_b:
            put(b, -0.5 * g)
            put(mean_b, -0.5 * g)
        else:
            put(b, -g)
        for node, sign in ((a, -1.0), (b, 1.0)):
            if node in self.nodes:
                self.heat(node, {k: sign * v for k, v in term.items()}, coef)
        return term

    def output(self, name: str, term: dict, coef: str | None = None) -> None:
        self._add((self.c0, self.d0, self.cf, self.df), self.outputs.index(name), term, coef)

    def build(self) -> BuiltNetwork:
        if np.any(np.isnan(self.capacity)):
            missing = [n for n, c in zip(self.nodes, self.capacity) if np.isnan(c)]
            raise ValueError(f"capacities missing for {missing}")
        return BuiltNetwork(self.nodes, self.inputs, self.coefs, self.outputs, self.capacity.copy(),
                            self.a0, self.b0, self.af, self.bf, self.c0, self.d0, self.cf, self.df)
