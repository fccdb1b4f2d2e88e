// Small SVG charts for the benchmarks' reports: lines on (log-)log axes and horizontal bars.
// Plain SVG 1.1 text, no script or external reference, readable on GitHub and in browsers.
#pragma once

#include <string>
#include <vector>

namespace penumbra::bench {

struct ChartSeries {
    std::string name;
    std::vector<double> x, y; // points in order; non-positive values are left out on log axes
    bool dashed = false;
};

struct LineChart {
    std::string title, xLabel, yLabel;
    bool logX = true, logY = true;
    std::vector<ChartSeries> series;
    std::vector<double> yMarks; // horizontal reference lines (e.g. relMSE 1e-2), labelled by value
};

struct ChartBar {
    std::string label;
    double value = 0; // bar length
    std::string note; // printed after the bar ("1.8x", "not reached", ...)
};

struct BarChart {
    std::string title, unit;
    bool logScale = false;
    std::vector<ChartBar> bars;
};

std::string svgLineChart(const LineChart& chart);
std::string svgBarChart(const BarChart& chart);

} // namespace penumbra::bench
