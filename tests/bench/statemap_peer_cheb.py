#!/usr/bin/env python3
"""Algorithm-matched NumPy peer of the state-map cells: the same
Chebyshev/correlation method as es_gamma_compute, batched over all cells of
the maps with numpy arrays, one einsum (BLAS underneath) a stage, the way a
competent NumPy user writes it (statemap_peer.py is the nodal n^2 algorithm
instead).

Per cell: m(X1, X2) = (M^-1)_12 at the (p+1)^2 Chebyshev node pairs (the
smoothed Green tensor from scipy.special.i0e/i1e, the four pole pairs of the
direct compliance sum), the 2-D Chebyshev transform of c = m X2 and
g = m X1, and Gamma1, Gamma2 as sums of products of the cycle-only spectra
(Zy T_a(X0) and T_b(X0), numpy rfft, matching half-wave parities), all cells
of a chunk in one einsum each. The analysis: Gamma sampled at 4n points by
one batched irfft, the extrema polished by Newton on Gamma', the roots
bracketed by sign changes and polished by safeguarded Newton, all brackets
of a chunk at once, the series summed from the powers of e^{ix} (one
complex exponential a point, then products) by einsum; the state by the paper's rule (stable root with the
widest basin). Same n and degree as the C code; the mirror symmetry of the
map is not used (every cell is computed).

usage: statemap_peer_cheb.py PRC.h5 CELLS.txt OUT.txt l sigma E nu kprime cheb x_max
CELLS.txt: "theta1 theta2 d" per line. OUT.txt: "# seconds S cpu C" (wall
and CPU time of the cells alone, not reading the input), then "dGamma dphi_star state" per cell.
Run it on one core: OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1.
"""
import sys
import time

import numpy as np

from peer_common import kernel_ab, read_inputs, write_results

CHUNK = 2048  # cells a batch: cache-sized (1024-2048 measured fastest; 4096 and all at once slower)


class Method:
    def __init__(self, X0, Zy, xmax, p, l, sigma, E, nu, k):
        n = len(X0)
        self.n, self.p, self.q, self.nm = n, p, p + 1, n // 2 + 1
        self.l, self.sigma, self.E, self.nu, self.k = l, sigma, E, nu, k
        lo, hi = min(X0.min(), -xmax), max(X0.max(), xmax)
        c, h = 0.5 * (hi + lo), 0.5 * (hi - lo) * (1 + 1e-12)
        half = n // 2
        self.halfwave = (n % 2 == 0 and lo == -hi
                         and np.abs(X0[:half] + X0[half:]).max() <= 1e-12 * xmax
                         and np.abs(Zy[:half] + Zy[half:]).max() <= 1e-12 * np.abs(Zy[:half]).max())
        if self.halfwave:
            c = 0.0
        q = self.q
        xi = np.cos(np.pi * (np.arange(q) + 0.5) / q)
        self.T = np.polynomial.chebyshev.chebvander(xi, p).T  # T[a, k] = T_a(xi_k)
        self.Xn = c + h * xi
        w = np.where(np.arange(q) == 0, 0.5, 1.0)
        self.W = (2.0 / q) ** 2 * np.outer(w, w)
        Tc = np.polynomial.chebyshev.chebvander((X0 - c) / h, p).T  # (q, n)
        A = np.fft.rfft(Zy[None, :] * Tc, axis=1) / n
        B = np.fft.rfft(Tc, axis=1) / n
        if self.halfwave:  # Zy T_a: harmonics of parity a + 1; T_b: parity b
            m = np.arange(self.nm)
            a = np.arange(q)[:, None]
            A = np.where((m[None, :] - a - 1) % 2 == 0, A, 0)
            B = np.where((m[None, :] - a) % 2 == 0, B, 0)
        # Gamma1_m = f sum_ab Cc_ab conj(A_am) B_bm, Gamma2_m = f sum_ab Cg_ab conj(B_am) A_bm
        self.P1 = (np.conj(A)[:, None, :] * B[None, :, :]).reshape(q * q, self.nm)
        self.P2 = (np.conj(B)[:, None, :] * A[None, :, :]).reshape(q * q, self.nm)
        e = np.array([1.0, 0.0])
        L = l + self.Xn
        K0 = (1.0 + nu) * (2.0 - nu) / (2.0 * np.sqrt(2.0 * np.pi) * E * sigma)
        self.Mself = 2.0 * (K0 - kernel_ab(L, 0 * L, e, e, sigma, nu, E))
        self.ns = 4 * n
        self.mm = np.arange(self.nm)
        two = np.where(self.mm > 0, 2.0, 1.0)
        self.weights = np.stack([two, -two * self.mm, -two * self.mm ** 2.0])

    def coefficients(self, t1, t2, d):
        """Gamma's Fourier coefficients c_m (m = 0..nm-1) for arrays of cells."""
        q, Xn = self.q, self.Xn
        e1 = np.stack([np.cos(t1), np.sin(t1)], axis=-1)[:, None, None, :]
        e2 = np.stack([np.cos(t2), np.sin(t2)], axis=-1)[:, None, None, :]
        a1 = (0.5 * (self.l + Xn))[None, :, None]
        a2 = (0.5 * (self.l + Xn))[None, None, :]
        D = d[:, None, None]
        M12 = 0.0
        for s, t in ((1, 1), (-1, -1), (1, -1), (-1, 1)):
            x = -D + s * a1 * e1[..., 0] - t * a2 * e2[..., 0]
            y = s * a1 * e1[..., 1] - t * a2 * e2[..., 1]
            M12 = M12 + s * t * kernel_ab(x, y, e1, e2, self.sigma, self.nu, self.E)
        det = self.Mself[None, :, None] * self.Mself[None, None, :] - M12 * M12
        F = -M12 / det
        T = self.T
        Cc = self.W * np.einsum("ai,nij,bj->nab", T, F * Xn[None, None, :], T, optimize=True)
        Cg = self.W * np.einsum("ai,nij,bj->nab", T, F * Xn[None, :, None], T, optimize=True)
        f = -1.0 / self.k
        G1 = f * np.einsum("nk,km->nm", Cc.reshape(-1, q * q), self.P1, optimize=True)
        G2 = f * np.einsum("nk,km->nm", Cg.reshape(-1, q * q), self.P2, optimize=True)
        if self.n % 2 == 0:  # the Nyquist term counts once
            G1[:, -1] = G1[:, -1].real * 0.5 + 1j * G1[:, -1].imag
            G2[:, -1] = G2[:, -1].real * 0.5 + 1j * G2[:, -1].imag
        size = np.abs(G1.real).sum(1) + np.abs(G1.imag).sum(1) + np.abs(G2.real).sum(1) + \
            np.abs(G2.imag).sum(1)
        return G2 - G1, size

    def series(self, c, x):
        """Gamma, Gamma', Gamma'' of coefficient rows c at points x (one per row)."""
        z = np.exp(1j * x)
        p = np.empty((len(x), self.nm), dtype=complex)  # z^m by products
        p[:, 0] = 1
        p[:, 1:] = z[:, None]
        np.cumprod(p[:, 1:], axis=1, out=p[:, 1:])
        e = p * c
        w = self.weights  # c_0 once, the rest twice; with m and -m^2
        v = np.einsum("nm,m->n", e.real, w[0])
        d1 = np.einsum("nm,m->n", e.imag, w[1])
        d2 = np.einsum("nm,m->n", e.real, w[2])
        return v, d1, d2

    def analyse(self, G, size):
        N, ns = G.shape[0], self.ns
        h = 2 * np.pi / ns
        sg = np.where(self.mm % 2 == 1, -1.0, 1.0)
        Y = np.zeros((N, ns // 2 + 1), dtype=complex)
        Y[:, :self.nm] = ns * sg * G
        Y[:, 0] = ns * G[:, 0].real
        b = np.fft.irfft(Y, ns, axis=1)  # Gamma at -pi + 2 pi i / ns
        rows = np.arange(N)
        ext = []
        for idx in (np.argmax(b, axis=1), np.argmin(b, axis=1)):
            x0 = -np.pi + idx * h
            x = x0.copy()
            run = np.ones(N, bool)
            far = np.zeros(N, bool)
            for _ in range(20):
                if not run.any():
                    break
                _, d1, d2 = self.series(G[run], x[run])
                step = np.where(d2 != 0, d1 / np.where(d2 != 0, d2, 1), 0)
                xr = x[run] - step
                moved = np.abs(xr - x0[run]) > h
                r_idx = np.flatnonzero(run)
                x[r_idx] = xr
                far[r_idx[moved]] = True
                run[r_idx[moved | (np.abs(step) < 1e-15) | (d2 == 0)]] = False
            v, _, _ = self.series(G, x)
            ext.append(np.where(far, b[rows, idx], v))
        gmax = np.maximum(ext[0], b.max(axis=1))
        gmin = np.minimum(ext[1], b.min(axis=1))
        dG = gmax - gmin
        # roots: sign changes between neighbouring samples (on the circle)
        a, c = b, np.roll(b, -1, axis=1)
        cell, i = np.nonzero((a == 0) | ((a < 0) & (c > 0)) | ((a > 0) & (c < 0)))
        lo = -np.pi + i * h
        hi = lo + h
        Gc = G[cell]
        flo, dlo, _ = self.series(Gc, lo)
        fhi, dhi, _ = self.series(Gc, hi)
        x = np.where(fhi != flo, lo - flo * h / np.where(fhi != flo, fhi - flo, 1), lo)
        at_lo = (flo == 0) | (((flo > 0) == (fhi > 0)) & (np.abs(flo) <= np.abs(fhi)))
        at_hi = ~at_lo & ((fhi == 0) | ((flo > 0) == (fhi > 0)))
        run = ~(at_lo | at_hi)
        a_, b_, fa = lo.copy(), hi.copy(), flo.copy()
        for _ in range(60):
            if not run.any():
                break
            r = np.flatnonzero(run)
            fx, dx, _ = self.series(Gc[r], x[r])
            same = (fx > 0) == (fa[r] > 0)
            a_[r] = np.where(same, x[r], a_[r])
            fa[r] = np.where(same, fx, fa[r])
            b_[r] = np.where(same, b_[r], x[r])
            xn = np.where(dx != 0, x[r] - fx / np.where(dx != 0, dx, 1), 0.5 * (a_[r] + b_[r]))
            bad = ~((xn > a_[r]) & (xn < b_[r]))
            xn = np.where(bad, 0.5 * (a_[r] + b_[r]), xn)
            stepn = np.abs(xn - x[r])
            x[r] = np.where(fx == 0, x[r], xn)
            done = (fx == 0) | (stepn <= 2e-16 * (1 + np.abs(xn))) | \
                   (b_[r] - a_[r] <= 4e-16 * (1 + np.abs(xn)))
            run[r[done]] = False
        x = np.where(at_lo, lo, np.where(at_hi, hi, x))
        _, slope, _ = self.series(Gc, x)
        x = np.angle(np.exp(1j * x))
        x = np.where(x < -np.pi + 16 * 2.2e-16 * np.pi, np.pi, x)
        # widest basin per cell (the roots of a cell are contiguous in 'cell')
        star = np.full(N, np.nan)
        stable = slope < 0
        nst = np.bincount(cell[stable], minlength=N)
        one = stable & (nst[cell] == 1)
        star[cell[one]] = x[one]
        starts = np.searchsorted(cell, rows)
        ends = np.searchsorted(cell, rows, side="right")
        for n_ in np.flatnonzero(nst > 1):
            rs, ss = x[starts[n_]:ends[n_]], slope[starts[n_]:ends[n_]]
            st = rs[ss < 0]
            un = rs[ss >= 0]
            order = np.argsort(st, kind="stable")
            best = -1.0
            for r0 in st[order]:
                right = np.min((un - r0) % (2 * np.pi), initial=2 * np.pi)
                left = np.min((r0 - un) % (2 * np.pi), initial=2 * np.pi)
                if left + right > best + 1e-12:
                    best, star[n_] = left + right, r0
        star[~(dG > 1e-13 * size)] = np.nan  # Gamma2 - Gamma1 cancels: no coupling
        a = np.abs(star)
        state = np.where(np.isnan(star), 2, np.where(a < 0.1, 0, np.where(np.abs(np.pi - a) < 0.1, 1, 2)))
        return dG, star, state


def main(argv):
    inputs = read_inputs(argv, __doc__, extra=2)
    if inputs is None:
        return 2
    out, (l, sigma, E, nu, k), X0, Zy, conf, (cheb, xmax) = inputs
    t0, c0 = time.perf_counter(), time.process_time()
    meth = Method(X0, Zy, float(xmax), int(cheb), l, sigma, E, nu, k)
    res = [meth.analyse(*meth.coefficients(*conf[s:s + CHUNK].T))
           for s in range(0, len(conf), CHUNK)]
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    dG, star, state = (np.concatenate(v) for v in zip(*res))
    write_results(out, "seconds %.9g cpu %.9g" % (seconds, cpu), zip(dG, star, state))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
