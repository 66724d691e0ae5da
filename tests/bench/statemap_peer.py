#!/usr/bin/env python3
"""NumPy/SciPy peer of the state-map cells, written the way a physicist would.

For each configuration (theta1, theta2, d) it computes the phase-coupling
function Gamma(dphi) of the dynamic geometry from the limit cycle X0 and the
phase sensitivity Zy of a bin/prc file, by direct nodal sums over psi:

  Gamma1(dphi_j) = <Zy(psi_i) (-m(X0_i, X0_{i+j}) X0_{i+j} / k)>_i
  Gamma2(dphi_j) = <Zy(psi_{i+j}) (-m(X0_i, X0_{i+j}) X0_i / k)>_i
  Gamma = Gamma2 - Gamma1,    m = (M^-1)_12 = -M12 / det M,

with the smoothed Green tensor from scipy.special.i0e/i1e and the compliance
sums on numpy arrays of all n^2 node pairs (np.roll-style index shifts).
dGamma = max - min and the roots come from the trigonometric interpolant of
the n samples (numpy FFT), refined with scipy.optimize.brentq; the state
follows the paper's rule (stable root with the widest basin; in-phase if
|dphi*| < 0.1, anti-phase if |pi - |dphi*|| < 0.1).

usage: statemap_peer.py PRC.h5 CELLS.txt OUT.txt l sigma E nu kprime
CELLS.txt: one "theta1 theta2 d" per line. OUT.txt: a "# seconds S" line
(time of the cells alone, not of reading the input), then one
"dGamma dphi_star state" per cell (state 0 in-phase, 1 anti-phase,
2 intermediate).
"""
import sys
import time

import numpy as np
from scipy import optimize

from peer_common import kernel_ab, read_inputs, write_results


def self_compliance(L, e, sigma, nu, E):
    """M_ii = 2 e.[K(0) - K(L e)].e for a cell of length L = l + X."""
    zero = np.zeros_like(L)
    return 2.0 * (kernel_ab(zero, zero, e, e, sigma, nu, E)
                  - kernel_ab(L * e[0], L * e[1], e, e, sigma, nu, E))


def cross_compliance(X1, X2, e1, e2, d, l, sigma, nu, E):
    """M12 = sum_{s,t} s t e1.K(r1^s - r2^t).e2, poles at +-(l+X)/2 e."""
    a1 = 0.5 * (l + X1)
    a2 = 0.5 * (l + X2)
    M12 = 0.0
    for s in (1, -1):
        for t in (1, -1):
            x = -d + s * a1 * e1[0] - t * a2 * e2[0]
            y = s * a1 * e1[1] - t * a2 * e2[1]
            M12 = M12 + s * t * kernel_ab(x, y, e1, e2, sigma, nu, E)
    return M12


def series(c, x, even):
    """Trigonometric interpolant c_0 + sum_m 2 Re(c_m e^{imx}) (c from
    rfft / n; the Nyquist term of even n once) and its derivative."""
    m = np.arange(len(c))
    w = np.where(m == 0, 1.0, 2.0)
    if even:
        w[-1] = 1.0
    e = np.exp(1j * m * x)
    return np.real(np.sum(w * c * e)), np.real(np.sum(w * 1j * m * c * e))


def gamma_cell(theta1, theta2, d, X0, Zy, p):
    l, sigma, E, nu, k = p
    n = len(X0)
    e1 = np.array([np.cos(theta1), np.sin(theta1)])
    e2 = np.array([np.cos(theta2), np.sin(theta2)])
    # all node pairs: rows psi_i, columns dphi_j; cell 2 sits at psi_i + dphi_j
    i = np.arange(n)[:, None]
    jj = np.arange(n)[None, :]
    shifted = (i + jj) % n
    X1 = np.broadcast_to(X0[:, None], (n, n))
    X2 = X0[shifted]
    # the self-compliances depend on one cell's extension only: n values each
    M11 = self_compliance(l + X0, e1, sigma, nu, E)[:, None]
    M22 = self_compliance(l + X0, e2, sigma, nu, E)[shifted]
    M12 = cross_compliance(X1, X2, e1, e2, d, l, sigma, nu, E)
    m = -M12 / (M11 * M22 - M12 * M12)
    G1 = -np.mean(Zy[:, None] * m * X2, axis=0) / k
    G2 = -np.mean(Zy[shifted] * m * X1, axis=0) / k
    G = G2 - G1
    # the interpolant, sampled finely (zero-padded inverse FFT) to bracket
    # extrema and roots; the Nyquist mode of even n is real and counts once
    c = np.fft.rfft(G) / n
    ns = 4 * n
    pad = np.zeros(ns // 2 + 1, dtype=complex)
    pad[:len(c)] = c * ns
    if n % 2 == 0:
        pad[len(c) - 1] *= 0.5
    fine = np.fft.irfft(pad, ns)
    xs = 2.0 * np.pi * np.arange(ns) / ns
    h = xs[1]

    even = n % 2 == 0

    def g(x):
        return series(c, x, even)[0]

    def dg(x):
        return series(c, x, even)[1]

    def extremum(k0):
        a, b = xs[k0] - h, xs[k0] + h
        if dg(a) * dg(b) < 0:
            x = optimize.brentq(dg, a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps)
            return g(x)
        return fine[k0]

    gmax = max(extremum(int(np.argmax(fine))), fine.max())
    gmin = min(extremum(int(np.argmin(fine))), fine.min())
    dGamma = gmax - gmin
    roots, slopes = [], []
    for q in range(ns):
        a, b = fine[q], fine[(q + 1) % ns]
        if a == 0:
            x = xs[q]
        elif a * b < 0:
            lo, hi = xs[q], xs[q] + h
            glo, ghi = g(lo), g(hi)
            if glo * ghi < 0:
                x = optimize.brentq(g, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
            else:  # FFT samples and the series round differently at a node root
                x = lo if abs(glo) < abs(ghi) else hi
        else:
            continue
        roots.append(np.angle(np.exp(1j * x)))  # wrapped to (-pi, pi]
        slopes.append(dg(x))
    best, star = -1.0, np.nan
    for r, s in zip(roots, slopes):
        if s >= 0:
            continue
        left = right = 2 * np.pi
        for u, su in zip(roots, slopes):
            if su < 0:
                continue
            right = min(right, (u - r) % (2 * np.pi))
            left = min(left, (r - u) % (2 * np.pi))
        if left + right > best + 1e-12:
            best, star = left + right, r
    if np.isnan(star):
        state = 2
    elif abs(star) < 0.1:
        state = 0
    elif abs(np.pi - abs(star)) < 0.1:
        state = 1
    else:
        state = 2
    return dGamma, star, state


def main(argv):
    inputs = read_inputs(argv, __doc__)
    if inputs is None:
        return 2
    out, p, X0, Zy, conf, _ = inputs
    t0 = time.perf_counter()
    res = [gamma_cell(t1, t2, d, X0, Zy, p) for t1, t2, d in conf]
    seconds = time.perf_counter() - t0
    write_results(out, "seconds %.9g" % seconds, res)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
