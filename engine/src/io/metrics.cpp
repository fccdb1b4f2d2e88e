// Image difference metrics over RGB (see image_io.h).
#include <algorithm>
#include <cmath>

#include "penumbra/image_io.h"

namespace penumbra {

Result<ImageMetrics> computeMetrics(const ImageF& test, const ImageF& reference, const MetricsOptions& options) {
    if (!test.sameSize(reference))
        return badInput("metrics: image sizes differ (" + std::to_string(test.width) + "x" +
                        std::to_string(test.height) + " vs " + std::to_string(reference.width) + "x" +
                        std::to_string(reference.height) + ")");
    if (test.pixelCount() == 0) return badInput("metrics: images are empty");
    ImageMetrics m;
    std::vector<float> abs;
    abs.reserve(test.pixelCount() * 3);
    double sq = 0, rel = 0;
    for (size_t p = 0; p < test.pixelCount(); ++p)
        for (size_t c = 0; c < 3; ++c) {
            const double t = test.pixels[p * 4 + c], r = reference.pixels[p * 4 + c], d = t - r;
            sq += d * d;
            rel += d * d / (r * r + options.epsilon);
            abs.push_back(float(std::fabs(d)));
            // A NaN or infinity anywhere must show, not vanish in std::max.
            m.maxAbs = std::isfinite(d) ? std::max(m.maxAbs, std::fabs(d)) : INFINITY;
        }
    const double n = double(abs.size());
    m.mse = sq / n;
    m.rmse = std::sqrt(m.mse);
    m.relMse = rel / n;
    // Nearest-rank percentile.
    const double q = std::clamp(options.percentile, 0.0, 100.0) / 100.0;
    const size_t k = std::min(abs.size() - 1, size_t(std::ceil(q * n)) == 0 ? 0 : size_t(std::ceil(q * n)) - 1);
    std::nth_element(abs.begin(), abs.begin() + ptrdiff_t(k), abs.end());
    m.percentileAbs = abs[k];
    return m;
}

} // namespace penumbra
