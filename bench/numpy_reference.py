#!/usr/bin/python3
"""The reference of issue 3: one ProMP conditioning on a full point at phase 0.5 in numpy, the way
a numpy user writes it (dense Psi, np.linalg.solve, K Psi Sigma), timed on this machine so that
BM_ProMPCondition/<dims>/<n> can be compared in the same conditions.

Usage: /usr/bin/python3 bench/numpy_reference.py   (Debian's python3-numpy)
"""
import timeit

import numpy as np


def basis(n, z, overlap=0.5):
    c = np.linspace(0.0, 1.0, n) if n > 1 else np.zeros(1)
    h = -1.0 / (8.0 * n * n * np.log(overlap))
    a = np.exp(-((z - c) ** 2) / (2.0 * h))
    return a / a.sum()


def condition(mean, cov, psi, noise, y):
    s = psi @ cov @ psi.T + noise
    k = np.linalg.solve(s, psi @ cov).T  # Sigma Psi^T S^-1 (S symmetric)
    return mean + k @ (y - psi @ mean), cov - k @ (psi @ cov)


def main():
    rng = np.random.default_rng(1)
    for dims, n in ((2, 10), (7, 20), (7, 35)):
        size = dims * n
        a = rng.standard_normal((size, size))
        cov = a @ a.T / size + 1e-3 * np.eye(size)
        mean = rng.standard_normal(size)
        psi = np.zeros((dims, size))
        phi = basis(n, 0.5)
        for d in range(dims):
            psi[d, d * n:(d + 1) * n] = phi
        noise = 1e-6 * np.eye(dims)
        y = rng.standard_normal(dims)
        timer = timeit.Timer(lambda: condition(mean, cov, psi, noise, y))
        loops, _ = timer.autorange()
        best = min(timer.repeat(repeat=5, number=loops)) / loops
        median = sorted(t / loops for t in timer.repeat(repeat=5, number=loops))[2]
        print(f"numpy condition {dims}/{n}: median {median * 1e6:.1f} us, best {best * 1e6:.1f} us")


if __name__ == "__main__":
    main()
