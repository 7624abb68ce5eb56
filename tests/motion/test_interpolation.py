import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robopose.motion.interpolation import (
    CONST,
    HERMITE,
    LINE,
    evaluate,
    evaluate_one,
    pchip_slope,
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
    u = np.linspace(0, 1, 201)
    q = evaluate(np.full(u.shape, HERMITE), u, v0, v1, h, m0, m1)
    tol = 1e-12 * (1 + abs(v0) + abs(v1))
    assert q.min() >= min(v0, v1) - tol and q.max() <= max(v0, v1) + tol


@given(finite, finite, positive, st.floats(0, 1))
def test_ends_are_exact_and_scalar_matches_vector(v0, v1, h, u):
    for shape in (CONST, LINE, HERMITE):
        arr = evaluate(np.array([shape] * 3), np.array([0.0, 1.0, u]), v0, v1, h, 0.3, -0.2)
        assert arr[0] == v0 and arr[1] == v1
        assert evaluate_one(shape, u, v0, v1, h, 0.3, -0.2) == float(arr[2])


def test_linear_is_exact_and_step_jumps_at_the_end():
    u = np.array([0.0, 0.25, 0.5, 0.999, 1.0])
    assert np.allclose(evaluate(np.full(5, LINE), u, 1.0, 3.0, 2.0, 0, 0), 1.0 + 2.0 * u, atol=1e-15)
    assert list(evaluate(np.full(5, CONST), u, 1.0, 3.0, 2.0, 0, 0)) == [1, 1, 1, 1, 3]


def test_zero_slopes_give_the_eased_smoothstep():
    u = np.linspace(0, 1, 11)
    q = evaluate(np.full(11, HERMITE), u, 0.0, 1.0, 1.0, 0.0, 0.0)
    assert np.allclose(q, 3 * u**2 - 2 * u**3)
