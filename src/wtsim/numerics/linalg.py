"""Dense linear algebra for small systems inside compiled kernels.

``solve`` (Gaussian elimination with partial pivoting) and ``expm`` (matrix
exponential by scaling and squaring with the (6,6) Pade approximant, Moler & Van
Loan 2003) for the on-line zero-order-hold discretisations of the electrical
network (:mod:`wtsim.dynamics.electric.dfig`, at every base step) and of the
thermal networks (:mod:`wtsim.numerics.thermal_network`, when their
coefficients change).  Off line (block construction) scipy.linalg is used instead.

References: C. Moler, C. Van Loan, Nineteen dubious ways to compute the exponential
of a matrix, twenty-five years later, SIAM Review 45 (2003); Golub & Van Loan,
Matrix Computations, 3.4 (partial pivoting).
"""
from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["solve", "expm"]


@njit(cache=True)
def solve(A, B):
    """X = A^-1 B by Gaussian elimination with partial pivoting (small dense systems;
    A and B are not modified).  Raises ValueError for a singular A."""
    n = A.shape[0]
    m = B.shape[1]
    LU = A.copy()
    X = B.copy()
    for k in range(n):
        piv = k
        big = abs(LU[k, k])
        for i in range(k + 1, n):
            if abs(LU[i, k]) > big:
                big = abs(LU[i, k])
                piv = i
        if big == 0.0:
            raise ValueError("singular matrix")
        if piv != k:
            for j in range(n):
                tmp = LU[k, j]
                LU[k, j] = LU[piv, j]
                LU[piv, j] = tmp
            for j in range(m):
                tmp = X[k, j]
                X[k, j] = X[piv, j]
                X[piv, j] = tmp
        inv = 1.0 / LU[k, k]
        for i in range(k + 1, n):
            f = LU[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, n):
                    LU[i, j] -= f * LU[k, j]
                for j in range(m):
                    X[i, j] -= f * X[k, j]
    for k in range(n - 1, -1, -1):
        inv = 1.0 / LU[k, k]
        for j in range(m):
            v = X[k, j]
            for i in range(k + 1, n):
                v -= LU[k, i] * X[i, j]
            X[k, j] = v * inv
    return X


@njit(cache=True)
def expm(M):
    """Matrix exponential: scaling and squaring with the (6,6) Pade approximant,
    evaluated with even and odd powers; ||M / 2^s||_1 <= 0.5 keeps the
    approximation error near machine precision."""
    n = M.shape[0]
    nrm = 0.0
    for j in range(n):
        s = 0.0
        for i in range(n):
            s += abs(M[i, j])
        if s > nrm:
            nrm = s
    sq = 0
    if nrm > 0.5:
        sq = int(np.ceil(np.log2(nrm / 0.5)))
    X = M / (2.0 ** sq)
    eye = np.eye(n)
    X2 = X @ X
    X4 = X2 @ X2
    X6 = X4 @ X2
    U = X @ (0.5 * eye + (1.0 / 66.0) * X2 + (1.0 / 15840.0) * X4)
    V = eye + (5.0 / 44.0) * X2 + (1.0 / 792.0) * X4 + (1.0 / 665280.0) * X6
    E = solve(V - U, V + U)
    for _ in range(sq):
        E = E @ E
    return E
