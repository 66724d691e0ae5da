"""What the two state-map peers share: statemap_peer.py (the nodal n^2
sums) and statemap_peer_cheb.py (the algorithm-matched Chebyshev method)
use the same Gaussian-smoothed Green tensor, read the same command line and
inputs and write the same output file.

Imported from the peers' own directory (python puts a script's directory
first on sys.path).
"""
import sys

import h5py
import numpy as np
from scipy import special


def kernel_ab(x, y, a, b, sigma, nu, E):
    """a.K(x, y).b of the Gaussian-smoothed surface Green tensor, for arrays
    of points and of unit vectors a, b (last axis 2)."""
    s4 = 4.0 * sigma * sigma
    X = (x * x + y * y) / s4
    i0 = special.i0e(X)
    i1 = special.i1e(X)
    # i1e(X)/X -> 1/2 at X = 0
    j = np.divide(i1, X, out=np.full_like(X, 0.5), where=X > 0)
    C = (1.0 + nu) / (np.sqrt(2.0 * np.pi) * E * sigma)
    ab = a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]
    ar = a[..., 0] * x + a[..., 1] * y
    br = b[..., 0] * x + b[..., 1] * y
    return C * (((1.0 - 0.5 * nu) * i0 - 0.5 * nu * i1) * ab + nu * j / s4 * ar * br)


def read_inputs(argv, usage, extra=0):
    """The command line PRC.h5 CELLS.txt OUT.txt l sigma E nu kprime and
    `extra` more arguments, read: (OUT.txt, (l, sigma, E, nu, k) with
    k = 2 pi sigma^2 kprime, X0 = /x and Zy = /Zy of PRC.h5, the rows
    "theta1 theta2 d" of CELLS.txt, the extra arguments as strings). None,
    with usage on stderr, for another number of arguments."""
    if len(argv) != 9 + extra:
        sys.stderr.write(usage)
        return None
    prc, cells, out = argv[1:4]
    l, sigma, E, nu, kprime = (float(v) for v in argv[4:9])
    k = 2.0 * np.pi * sigma * sigma * kprime
    with h5py.File(prc, "r") as f:
        X0 = np.array(f["/x"], dtype=float)
        Zy = np.array(f["/Zy"], dtype=float)
    return out, (l, sigma, E, nu, k), X0, Zy, np.loadtxt(cells, ndmin=2), argv[9:]


def write_results(out, header, rows):
    """OUT.txt: the line "# header", then "dGamma dphi_star state" per row."""
    with open(out, "w") as f:
        f.write("# %s\n" % header)
        for dG, star, state in rows:
            f.write("%.17g %.17g %d\n" % (dG, star, state))
