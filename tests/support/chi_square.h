// Pearson's chi-square goodness-of-fit test for sampling routines: observed counts per cell
// against the counts a pdf predicts, with the p-value from the regularized upper incomplete
// gamma function Q(dof / 2, x / 2) (series below a + 1, Lentz's continued fraction above).
// Cells whose expected count is under 5 are pooled into one, as the test requires.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace penumbra::test {

// Q(a, x) = Gamma(a, x) / Gamma(a), a > 0, x >= 0.
inline double upperGammaQ(double a, double x) {
    if (x <= 0.0) return 1.0;
    const double logPrefix = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1.0) { // P by its series, Q = 1 - P
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 1000 && std::fabs(term) > std::fabs(sum) * 1e-15; ++n)
            sum += term *= x / (a + n);
        return 1.0 - sum * std::exp(logPrefix);
    }
    const double tiny = 1e-300; // Lentz's method for the continued fraction
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 1000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        d = std::fabs(d) < tiny ? tiny : d;
        c = b + an / c;
        c = std::fabs(c) < tiny ? tiny : c;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::fabs(delta - 1.0) < 1e-15) break;
    }
    return std::exp(logPrefix) * h;
}

struct ChiSquareResult {
    double statistic = 0;
    int degreesOfFreedom = 0;
    double pValue = 0;
};

// `observed` and `expected` per cell (the same total); `estimatedParameters` is subtracted
// from the degrees of freedom.
inline ChiSquareResult chiSquare(const std::vector<double>& observed, const std::vector<double>& expected,
                                 int estimatedParameters = 0) {
    ChiSquareResult r;
    double pooledObserved = 0, pooledExpected = 0;
    int cells = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5.0) {
            pooledObserved += observed[i];
            pooledExpected += expected[i];
            continue;
        }
        r.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        ++cells;
    }
    if (pooledExpected >= 5.0) {
        r.statistic += (pooledObserved - pooledExpected) * (pooledObserved - pooledExpected) / pooledExpected;
        ++cells;
    } else if (pooledObserved > 0 && pooledExpected == 0) {
        r.statistic = INFINITY; // samples where the pdf says none can be
    }
    r.degreesOfFreedom = cells - 1 - estimatedParameters;
    r.pValue = r.degreesOfFreedom > 0 ? upperGammaQ(0.5 * r.degreesOfFreedom, 0.5 * r.statistic) : 0.0;
    return r;
}

} // namespace penumbra::test
