"""The closed forms of tools/benchmark_strength.py against their known limits and an independent
numerical solution."""

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import benchmark_strength as bs  # noqa: E402

DP, K = 148.9, 9810.0  # the faithful sheet's plate rigidity [N m], rho_w g [N/m^3]
BETA = (K / (4.0 * DP)) ** 0.25


def test_end_load_alone_is_hetenyis():
    # semi-infinite beam on a Winkler foundation, end force V: M_max = 0.3224 V / beta at
    # pi / (4 beta) (exp(-pi/4) sin(pi/4) = 0.32240)
    m, x = bs.beam_column_moment(1.0, 0.0, 0.0, DP, K)
    assert m * BETA == pytest.approx(math.exp(-math.pi / 4) * math.sin(math.pi / 4), rel=1e-6)
    assert x * BETA == pytest.approx(math.pi / 4, abs=2e-3)


def test_end_moment_alone_decays_from_the_end():
    # end moment M0: M(x) = M0 exp(-beta x) (cos beta x + sin beta x), largest at the end
    m, x = bs.beam_column_moment(0.0, 0.0, 2.5, DP, K)
    assert m == pytest.approx(2.5, rel=1e-9)
    assert x == 0.0


def test_axial_compression_against_a_finite_difference_solution():
    # the beam-column D w'''' + N w'' + k w = 0 with D w''(0) = 0, D w'''(0) + N w'(0) = V,
    # solved by central differences on a long beam (w and w' vanishing at its far end)
    import numpy as np

    v, n = 48.6, 2.54 * 48.6
    length, cells = 12.0 / BETA, 1500
    dx = length / cells
    a = np.zeros((cells + 5, cells + 5))
    rhs = np.zeros(cells + 5)
    # unknowns w_{-2} .. w_{cells+2}; index i + 2
    for i in range(cells + 1):
        r = i + 2
        a[r, r - 2:r + 3] += DP * np.array([1, -4, 6, -4, 1]) / dx**4
        a[r, r - 1:r + 2] += n * np.array([1, -2, 1]) / dx**2
        a[r, r] += K
    # the free end: zero moment and the shear balance
    a[0, 1:4] = np.array([1, -2, 1]) / dx**2
    a[1, 0:5] = DP * np.array([-0.5, 1, 0, -1, 0.5]) / dx**3 + n * np.array([0, -0.5, 0, 0.5, 0]) / dx
    rhs[1] = v
    # the far end: clamped at rest
    a[-2, -3] = 1.0
    a[-1, -4:-1] = np.array([-0.5, 0, 0.5])
    w = np.linalg.solve(a, rhs)
    moment = DP * (w[1:-3] - 2 * w[2:-2] + w[3:-1]) / dx**2
    m, x = bs.beam_column_moment(v, n, 0.0, DP, K)
    assert moment.max() == pytest.approx(m, rel=2e-3)
    assert x == pytest.approx(moment.argmax() * dx, abs=0.01)
    # the compression raises the largest moment: 13 % at the faithful sheet's breaking loads
    assert m / (0.3224 * v / BETA) == pytest.approx(1.13, abs=0.01)


def test_beyond_buckling_is_refused():
    with pytest.raises(bs.BenchmarkError, match="buckling load"):
        bs.beam_column_moment(1.0, 2.0 * math.sqrt(K * DP), 0.0, DP, K)
