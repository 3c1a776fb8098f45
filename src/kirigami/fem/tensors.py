"""Fourth-order tensor patterns of the material tangents, for batches of ``dim x dim`` tensors
(``X[a, d, ...]``, the trailing axes the quadrature points): what the derivatives of ``F``, ``F^-T``
and ``ln J`` by ``F`` are built from, in 2D (the sheet) and 3D (the solid cell)."""

from __future__ import annotations

import numpy as np


def identity4(shape, dim: int) -> np.ndarray:
    """``delta_ab delta_df`` as ``I4[a, d, b, f]`` (``dF_ad / dF_bf``) broadcast to ``shape``."""
    eye = np.eye(dim)
    I4 = np.einsum("ab,df->adbf", eye, eye)
    return np.broadcast_to(I4.reshape(dim, dim, dim, dim, *([1] * len(shape))), (dim, dim, dim, dim, *shape))


def outer(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """``X[a, d] Y[b, f]``."""
    return np.einsum("ad...,bf...->adbf...", X, Y)


def cross(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """``X[a, f] Y[b, d]`` (the derivative pattern of ``F^-T``)."""
    return np.einsum("af...,bd...->adbf...", X, Y)
