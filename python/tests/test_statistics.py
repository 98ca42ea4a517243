"""The module's statistics (analysis/statistics in C++, what icedem ensemble and the tools use)
against SciPy's independent implementation (python3-scipy): Student's t distribution, the
Student-t interval of a mean and Welch's interval of a difference of means."""

import math

import pytest

import icedem

scipy_stats = pytest.importorskip("scipy.stats")


@pytest.mark.parametrize("df", [0.5, 1, 2, 2.7, 3, 4, 7, 12.3, 30, 100, 1e4])
@pytest.mark.parametrize("p", [0.5, 0.6, 0.9, 0.975, 0.995, 0.025])
def test_t_quantile_and_cdf_match_scipy(p, df):
    # SciPy's quantile (1.10, Debian 12) is good to a few 1e-9 (measured against mpmath at 40
    # digits: t_{0.9, 3} 2.1e-9 relative off; icedem's to 1e-15, test_t_quantile_against_mpmath);
    # its CDF to about 1e-15
    t = icedem.student_t_quantile(p, df)
    assert t == pytest.approx(scipy_stats.t.ppf(p, df), rel=1e-8, abs=1e-12)
    assert scipy_stats.t.cdf(t, df) == pytest.approx(p, rel=1e-13)
    assert icedem.student_t_cdf(1.7, df) == pytest.approx(scipy_stats.t.cdf(1.7, df), rel=1e-13)


@pytest.mark.parametrize("p, df", [(0.6, 30), (0.9, 3), (0.975, 4), (0.995, 2.7), (0.975, 1e4)])
def test_t_quantile_against_mpmath(p, df):
    mp = pytest.importorskip("mpmath")
    mp.mp.dps = 40
    t = icedem.student_t_quantile(p, df)
    x = mp.mpf(df) / (mp.mpf(df) + mp.mpf(t) ** 2)
    cdf = 1 - mp.betainc(mp.mpf(df) / 2, mp.mpf(1) / 2, 0, x, regularized=True) / 2
    # the header promises about 1e-12 relative in t: |P(T <= t) - p| within 1e-13 here
    assert float(cdf - p) == pytest.approx(0.0, abs=1e-13)


def test_t_quantile_refuses_what_has_none():
    for p, df in ((0.0, 3.0), (1.0, 3.0), (0.5, 0.0), (0.9, -1.0)):
        with pytest.raises(ValueError):
            icedem.student_t_quantile(p, df)


@pytest.mark.parametrize("values", [[1.0, 2.0], [3.1, 2.9, 3.4, 3.0, 2.2], list(range(24))])
def test_mean_interval_matches_scipy(values):
    m = icedem.mean_interval(values)
    lo, hi = scipy_stats.t.interval(0.95, len(values) - 1, loc=sum(values) / len(values),
                                    scale=scipy_stats.sem(values))
    assert m["low"] == pytest.approx(lo, rel=1e-10)
    assert m["high"] == pytest.approx(hi, rel=1e-10)


def test_welch_difference_matches_scipy():
    a = [99.3, 91.0, 104.2, 97.7, 103.5]
    b = [122.3, 110.8, 131.0, 119.9, 127.6, 125.1]
    w = icedem.welch_difference(a, b)
    r = scipy_stats.ttest_ind(b, a, equal_var=False)
    # the same t statistic and the same degrees of freedom as SciPy's Welch test
    va = scipy_stats.tvar(a) / len(a)
    vb = scipy_stats.tvar(b) / len(b)
    assert w["difference"] / math.sqrt(va + vb) == pytest.approx(r.statistic, rel=1e-12)
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    assert w["df"] == pytest.approx(df, rel=1e-12)
    # the interval's half-width: where SciPy's two-sided p of the test is exactly 5 %
    p_at_edge = 2 * scipy_stats.t.sf(w["half_width"] / math.sqrt(va + vb), w["df"])
    assert p_at_edge == pytest.approx(0.05, rel=1e-9)


def test_welch_difference_too_few_and_no_scatter():
    assert icedem.welch_difference([1.0], [2.0, 3.0])["half_width"] is None
    w = icedem.welch_difference([1.0, 1.0], [2.0, 2.0, None])
    assert w["difference"] == 1.0 and w["half_width"] == 0.0 and w["df"] is None
    assert w["n_b"] == 2
