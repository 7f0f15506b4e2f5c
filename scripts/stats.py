"""Statistics for scripts/aggregate, in plain Python (the machine has no SciPy): the normal
95% interval of a mean, as the report plots it, and for a difference of two groups' means,
Welch's t interval and the exact permutation test."""
import itertools
import math
import random


def mean_ci(xs):
    """The mean of xs and the half-width of its normal 95% interval, 1.96 std / sqrt(n)."""
    n = len(xs)
    m = sum(xs) / n
    if n < 2:
        return m, 0.0
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return m, 1.96 * sd / math.sqrt(n)


def student_t_quantile(prob, df):
    """The prob quantile (prob > 0.5) of Student's t with df degrees of freedom (df >= 1, not
    necessarily whole: Welch's), by bisection on its tail P(T > t) = I_x(df/2, 1/2) / 2 at
    x = df / (df + t^2)."""
    lo, hi = 0.0, 1e4
    for _ in range(200):
        t = (lo + hi) / 2
        if 0.5 * beta_regularized(df / 2, 0.5, df / (df + t * t)) > 1 - prob:
            lo = t
        else:
            hi = t
    return (lo + hi) / 2


def beta_regularized(a, b, x):
    """I_x(a, b), the regularized incomplete beta function: its continued fraction, evaluated
    by the modified Lentz method, on the side of x where it converges fast."""
    if x <= 0 or x >= 1:
        return 0.0 if x <= 0 else 1.0
    if x > (a + 1) / (a + b + 2):
        return 1 - beta_regularized(b, a, 1 - x)
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x)
                     + b * math.log(1 - x)) / a
    tiny = 1e-300
    floor = lambda v: v if abs(v) > tiny else tiny
    c, d = 1.0, 1 / floor(1 - (a + b) * x / (a + 1))
    h = d
    for m in range(1, 500):
        for num in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                    -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1 / floor(1 + num * d)
            c = floor(1 + num / c)
            h *= d * c
        if abs(d * c - 1) < 1e-15:
            break
    return front * h


def welch(a, b):
    """mean(a) - mean(b), the half-width of its 95% Welch t interval, and Welch's degrees of
    freedom (len(a), len(b) >= 2)."""
    (ma, va), (mb, vb) = [(sum(x) / len(x), sum((v - sum(x) / len(x)) ** 2 for v in x)
                           / (len(x) - 1) / len(x)) for x in (a, b)]  # variances of the means
    if va + vb == 0:
        return ma - mb, 0.0, math.inf
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return ma - mb, student_t_quantile(0.975, df) * math.sqrt(va + vb), df


def permutation_p(a, b):
    """The two-sided permutation test of equal means: how many of the splits of a + b into
    groups of len(a) and len(b) give a difference of means at least as large as the observed
    one, and how many splits there are. Exact (every split) up to a million, else 100,000
    splits drawn with a fixed seed."""
    pooled, k = a + b, len(a)
    total, n = sum(pooled), len(pooled)
    observed = abs(sum(a) / k - sum(b) / len(b))
    if math.comb(n, k) <= 10 ** 6:
        splits = itertools.combinations(range(n), k)
    else:
        rng = random.Random(0)
        splits = (rng.sample(range(n), k) for _ in range(100000))
    count = count_at_least = 0
    for idx in splits:
        s = sum(pooled[i] for i in idx)
        # as large up to rounding: a split's sums come in another order than the observed one's
        count_at_least += abs(s / k - (total - s) / (n - k)) >= observed * (1 - 1e-9)
        count += 1
    return count_at_least, count
