import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robopose.motion.interpolation import (
    CONST,
    HERMITE,
    LINE,
    coefficients,
    derivatives,
    pchip_slope,
    polynomial,
)

finite = st.floats(-10, 10, allow_nan=False)
positive = st.floats(0.01, 5.0)


@given(finite, finite, positive, positive)
def test_pchip_slope_is_zero_at_extrema_and_bounded_by_three_secants(left, right, hl, hr):
    m = pchip_slope(left, right, hl, hr)
    if left * right <= 0:
        assert m == 0.0
    else:
        assert np.sign(m) == np.sign(left)
        assert abs(m) <= 3 * min(abs(left), abs(right)) * (1 + 1e-12)


@given(finite, finite, positive, finite, finite, positive)
def test_monotone_hermite_stays_between_its_end_values(v0, v1, h, left, right, h_out):
    secant = (v1 - v0) / h
    m0 = pchip_slope(left, secant, h_out, h)
    m1 = pchip_slope(secant, right, h, h_out)
    q = polynomial(coefficients(HERMITE, v0, v1, h, m0, m1), np.linspace(0, h, 201))
    tol = 1e-12 * (1 + abs(v0) + abs(v1))
    assert q.min() >= min(v0, v1) - tol and q.max() <= max(v0, v1) + tol


@given(finite, finite, positive, finite, finite)
def test_segments_start_at_v0_and_moving_ones_end_at_v1(v0, v1, h, m0, m1):
    for shape in (CONST, LINE, HERMITE):
        c = coefficients(shape, v0, v1, h, m0, m1)
        assert polynomial(c, 0.0) == v0
        end = polynomial(c, h)
        expected = v0 if shape == CONST else v1
        assert abs(end - expected) <= 1e-12 * (1 + abs(v0) + abs(v1) + h * (abs(m0) + abs(m1)))
    velocity, _ = derivatives(coefficients(HERMITE, v0, v1, h, m0, m1), np.array([0.0, h]))
    assert np.allclose(velocity, [m0, m1], rtol=1e-9, atol=1e-9 * (1 + abs(v1 - v0) / h))


def test_linear_is_exact_with_constant_velocity():
    tau = np.array([0.0, 0.5, 1.0, 1.999])
    c = coefficients(LINE, 1.0, 3.0, 2.0, 0, 0)
    assert np.array_equal(polynomial(c, tau), 1.0 + tau)
    velocity, acceleration = derivatives(c, tau)
    assert np.all(velocity == 1.0) and np.all(acceleration == 0.0)


def test_zero_slopes_give_the_eased_smoothstep():
    u = np.linspace(0, 1, 11)
    q = polynomial(coefficients(HERMITE, 0.0, 1.0, 2.0, 0.0, 0.0), 2.0 * u)
    assert np.allclose(q, 3 * u**2 - 2 * u**3, atol=1e-15)
