"""Generates core/data/smooth_rgb_basis.csv: the linear RGB -> spectrum basis of the path
integrator (docs/ARCHITECTURE.md, "The hybrid colour along paths").

U(rgb) = r S_r + g S_g + b S_b with S_c(l) = D65n(l) rho_c(l), D65n = D65 / Y_D65 (the spectrum
of linear-sRGB white). The partition rho_r + rho_g + rho_b = 1 makes U(1, 1, 1) = D65n, and
RGB(S_c) = e_c makes RGB(U(rgb)) = rgb exactly (RGB = the sRGB matrix times the 1 nm CIE 1931
XYZ sum). Among all such partitions with 0 <= rho_c (hence <= 1) this is the smoothest: the
minimum of sum_c |D2 rho_c|^2 (second differences on 5 nm nodes, linear interpolation to 1 nm),
a quadratic programme solved by a primal active-set method on the bounds.

Usage: /usr/bin/python3 tools/smooth_rgb_basis.py [output.csv]   (numpy only)
"""
import pathlib
import sys

import numpy as np

DATA = pathlib.Path(__file__).resolve().parents[1] / "core" / "data"
NODE_STEP_NM = 5
LINEAR_SRGB_FROM_XYZ = np.array([[3.240454162, -1.537138513, -0.498531410],
                                 [-0.969266031, 1.876010845, 0.041556018],
                                 [0.055643431, -0.204025914, 1.057225188]])


def table(name, columns):
    rows = []
    for line in (DATA / name).read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        try:
            rows.append([float(v) for v in line.split(",")[:columns]])
        except ValueError:
            continue  # the header line
    return np.array(rows)


def solve_bounded_qp(hessian, constraints, rhs, ridge=1e-10, max_iterations=500):
    """min 1/2 x'Hx s.t. Cx = d, x >= 0 by a primal active-set method on the bounds."""
    n = hessian.shape[0]
    fixed = np.zeros(n, bool)

    def equality_qp():
        free = ~fixed
        h = hessian[np.ix_(free, free)] + ridge * np.eye(free.sum())
        c = constraints[:, free]
        m = c.shape[0]
        kkt = np.block([[h, c.T], [c, np.zeros((m, m))]])
        s = np.linalg.lstsq(kkt, np.concatenate([np.zeros(free.sum()), rhs]), rcond=None)[0]
        x = np.zeros(n)
        x[free] = s[:free.sum()]
        return x, s[free.sum():]

    x, lam = equality_qp()
    for _ in range(max_iterations):
        negative = x < -1e-12
        if negative.any():
            fixed |= negative
            x, lam = equality_qp()
            continue
        # Multipliers of the active bounds: KKT gives H x + C' lam - mu = 0 with mu >= 0.
        mu = hessian @ x + constraints.T @ lam
        release = np.where(fixed & (mu < -1e-10))[0]
        if len(release) == 0:
            return np.maximum(x, 0.0)
        fixed[release[np.argmin(mu[release])]] = False
        x, lam = equality_qp()
    raise RuntimeError("active set did not converge")


def smooth_partition():
    lam = np.arange(360, 831)
    cmf = table("cie1931_2deg_cmf.csv", 4)
    d65 = table("cie_illuminant_d65.csv", 2)
    xyz_bar = np.stack([np.interp(lam, cmf[:, 0], cmf[:, i], left=0, right=0) for i in (1, 2, 3)], 1)
    white = np.interp(lam, d65[:, 0], d65[:, 1])
    white /= (white * xyz_bar[:, 1]).sum()
    nodes = np.arange(360, 831, NODE_STEP_NM)
    k = len(nodes)
    interpolate = np.stack([np.interp(lam, nodes, np.eye(k)[j]) for j in range(k)], 1)
    rgb_of_rho = LINEAR_SRGB_FROM_XYZ @ (xyz_bar.T * white) @ interpolate  # 3 x k
    d2 = np.diff(np.eye(k), 2, axis=0)
    hessian = np.kron(np.eye(3), d2.T @ d2)
    zeros = np.zeros((3, k))
    identity = np.eye(k)
    constraints = np.vstack([np.hstack([identity, identity, identity]),
                             np.hstack([rgb_of_rho, zeros, zeros]),
                             np.hstack([zeros, rgb_of_rho, zeros])])
    rhs = np.concatenate([np.ones(k), [1, 0, 0], [0, 1, 0]])
    x = solve_bounded_qp(hessian, constraints, rhs)
    rho = np.stack([interpolate @ x[c * k:(c + 1) * k] for c in range(3)], 1)
    return lam, rho / rho.sum(1, keepdims=True)


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else DATA / "smooth_rgb_basis.csv"
    lam, rho = smooth_partition()
    lines = [
        "# Smooth partition of unity rho_r + rho_g + rho_b = 1 for the linear RGB -> spectrum basis",
        "# S_c = D65n * rho_c of the path integrator: RGB(S_c) = e_c exactly (CIE 1931 2 deg, 1 nm,",
        "# linear sRGB), 0 <= rho_c <= 1, minimum second-difference norm on 5 nm nodes.",
        "# Computed by tools/smooth_rgb_basis.py from cie1931_2deg_cmf.csv and cie_illuminant_d65.csv",
        "# (CIE, CC BY-SA 4.0): an adaptation of those datasets, shared under the same licence.",
        "wavelength_nm,rho_r,rho_g,rho_b",
    ]
    lines += [f"{int(l)},{r:.7f},{g:.7f},{b:.7f}" for l, (r, g, b) in zip(lam, rho)]
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
