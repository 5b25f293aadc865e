"""The local fits in NumPy, batched over rows: the oracle of `crustmesh._native`'s kernels.

The same mathematics as cpp/local_fits.cpp through LAPACK's eigh and solve: the frame of each
unit-scaled neighbourhood from its centred covariance, the quadric's normal equations
regularised by 1e-9 I.
"""

import numpy as np


def _frames(pts, index, reach):
    scale = np.where(reach > 0, reach, 1.0)
    local = (pts[index] - pts[index[:, :1]]) / scale[:, None, None]
    centred = local - local.mean(axis=1, keepdims=True)
    _, frame = np.linalg.eigh(np.matmul(centred.transpose(0, 2, 1), centred))
    uvw = np.matmul(local, frame)  # column 0: along the smallest axis
    return scale, frame, uvw[..., 0], uvw[..., 1], uvw[..., 2]


def _fit(h, x, y, weight):
    design = np.stack([x * x, x * y, y * y, x, y, np.ones_like(x)], axis=-1) * weight[..., None]
    h = h * weight
    design_t = design.transpose(0, 2, 1)
    coef = np.linalg.solve(np.matmul(design_t, design) + 1e-9 * np.eye(6),
                           np.matmul(design_t, h[..., None]))
    residual = h - np.matmul(design, coef)[..., 0]
    return coef[:, :, 0], np.einsum("nk,nk->n", residual, residual)


def quadric_fits(pts, index, reach):
    """(M,) RMS residual and (M, 3) offset onto the fit, as `_native.quadric_fits`."""
    scale, frame, h, x, y = _frames(pts, index, reach)
    coef, squares = _fit(h, x, y, np.ones_like(x))
    rms = np.sqrt(squares / (index.shape[1] - 6))
    offset = (coef[:, 5] * scale)[:, None] * frame[:, :, 0]
    ok = reach > 0
    return np.where(ok, rms * scale, 0.0), np.where(ok[:, None], offset, 0.0)


def cylinder_fits(pts, index, reach, radius):
    """(M,) residual variance and (M,) density, as `_native.cylinder_fits`."""
    scale, _, h, x, y = _frames(pts, index, reach)
    inside = (x * x + y * y < radius**2).astype(float)
    _, squares = _fit(h, x, y, inside)
    count = inside.sum(axis=1)
    dof = count - 6
    with np.errstate(divide="ignore", invalid="ignore"):
        median_chi2 = (1 - 2 / (9 * dof)) ** 3
        variance = squares / (dof * median_chi2) * scale**2
    variance = np.where((dof >= 4) & (reach > 0), variance, np.nan)
    return variance, count / (np.pi * (radius * scale) ** 2)
