"""The finite-element mesh of a blade: nodes, elements, and the distributed tension and density.

Units: those of the blade. Root first.
"""

from __future__ import annotations

import numpy as np

from ..blade import Blade
from ..checks import BENDING_AXES

AXES = BENDING_AXES

# 4-point Gauss-Legendre on [0, 1]: exact to degree 7 (mass: degree 6; T N'N': degree 6)
GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(4)
GAUSS_X = 0.5 * (GAUSS_X + 1.0)
GAUSS_W = 0.5 * GAUSS_W


class Mesh:
    """Nodes, elements and the distributed properties of a blade (root first)."""

    def __init__(self, blade: Blade, eps: int, mass_model: str, extra: np.ndarray, Om: float):
        r = blade.radius
        n_st = r.size
        self.n_st, self.eps = n_st, eps
        seg = np.diff(r)
        frac = np.arange(eps) / eps
        nodes = (r[:-1, None] + seg[:, None] * frac[None, :]).ravel()
        self.nodes = np.concatenate([nodes, r[-1:]])
        self.station_node = np.arange(n_st) * eps
        self.h = np.diff(self.nodes)
        self.seg_of_el = np.repeat(np.arange(n_st - 1), eps)
        self.a = self.nodes[:-1]
        m = blade.mass + extra
        self.lumped = mass_model == "lumped"
        if self.lumped:
            # Eq. 24: tension of the segment inboard of station j = Omega^2 sum_{i >= j} m_i r_i
            t_station = np.cumsum((m * r)[::-1])[::-1] * Om**2
            self.t_seg = t_station[1:]
            self.point = m
            self.rho_lo = self.rho_hi = np.zeros(n_st - 1)
        else:
            trib = np.zeros(n_st)
            trib[:-1] += seg / 2
            trib[1:] += seg / 2
            dens = blade.mass / trib
            self.rho_lo, self.rho_hi = dens[:-1], dens[1:]  # inner and outer half of each segment
            self.point = extra
            self.mid = r[:-1] + seg / 2
            # tension at each station (just inboard of it, its point mass included) and at each midpoint
            t_in = np.zeros(n_st)
            t_mid = np.zeros(n_st - 1)
            acc = 0.0
            for j in range(n_st - 1, -1, -1):
                acc += extra[j] * r[j]
                t_in[j] = acc
                if j > 0:
                    k = j - 1
                    acc += self.rho_hi[k] * (r[j] ** 2 - self.mid[k] ** 2) / 2
                    t_mid[k] = acc
                    acc += self.rho_lo[k] * (self.mid[k] ** 2 - r[k] ** 2) / 2
            self.t_in, self.t_mid, self.Om2 = t_in * Om**2, t_mid * Om**2, Om**2
        self.r = r

    def tension(self, seg: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Tension at radius x inside segment ``seg`` (force)."""
        if self.lumped:
            return self.t_seg[seg]
        r_out = self.r[seg + 1]
        outer = x >= self.mid[seg]
        # x is inboard of the outer station: its point mass pulls on x (t_in includes it)
        t_hi = self.t_in[seg + 1] + self.Om2 * self.rho_hi[seg] * (r_out**2 - x**2) / 2
        t_lo = self.t_mid[seg] + self.Om2 * self.rho_lo[seg] * (self.mid[seg] ** 2 - x**2) / 2
        return np.where(outer, t_hi, t_lo)

    def density(self, seg: np.ndarray, x: np.ndarray) -> np.ndarray:
        if self.lumped:
            return np.zeros_like(x)
        return np.where(x >= self.mid[seg], self.rho_hi[seg], self.rho_lo[seg])

    def pieces(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Quadrature points: element index, local xi, weight*h (pieces split at the segment midpoints)."""
        a, h, seg = self.a, self.h, self.seg_of_el
        b = a + h
        if self.lumped:
            cuts = np.stack([a, b], axis=1)
        else:
            mid = self.mid[seg]
            inside = (mid > a + 1e-12 * h) & (mid < b - 1e-12 * h)
            m = np.where(inside, mid, b)
            cuts = np.stack([a, m, b], axis=1)
        els, xis, wts = [], [], []
        for p in range(cuts.shape[1] - 1):
            lo, hi = cuts[:, p], cuts[:, p + 1]
            length = hi - lo
            x = lo[:, None] + length[:, None] * GAUSS_X[None, :]
            xis.append((x - a[:, None]) / h[:, None])
            wts.append(length[:, None] * GAUSS_W[None, :])
            els.append(np.broadcast_to(np.arange(a.size)[:, None], x.shape))
        return np.concatenate(els, 1), np.concatenate(xis, 1), np.concatenate(wts, 1)
