// SVG line and bar charts (svg_chart.h).
#include "svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace penumbra::bench {

namespace {

// A qualitative palette that stays apart for colour-blind readers (Okabe and Ito).
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00",
                                    "#56B4E9", "#000000", "#F0E442", "#999999", "#882255"};

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '<')
            out += "&lt;";
        else if (c == '>')
            out += "&gt;";
        else if (c == '&')
            out += "&amp;";
        else if (c == '"')
            out += "&quot;";
        else
            out += c;
    }
    return out;
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

struct Axis {
    double lo = 0, hi = 1;
    bool log = false;
    double map(double v, double p0, double p1) const {
        const double a = log ? std::log10(v) : v, l = log ? std::log10(lo) : lo, h = log ? std::log10(hi) : hi;
        return p0 + (a - l) / (h - l) * (p1 - p0);
    }
    // Ticks: the powers of ten inside a log axis, about six round steps on a linear one.
    std::vector<double> ticks() const {
        std::vector<double> t;
        if (log) {
            for (double e = std::floor(std::log10(lo)); e <= std::ceil(std::log10(hi)); ++e) {
                const double v = std::pow(10.0, e);
                if (v >= lo * 0.999 && v <= hi * 1.001) t.push_back(v);
            }
            return t;
        }
        const double raw = (hi - lo) / 6.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
        const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
        for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
            t.push_back(v);
        return t;
    }
};

// The data's range, widened to whole decades on log axes (a margin on linear ones).
Axis axisOver(const std::vector<double>& values, bool log) {
    Axis a;
    a.log = log;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double v : values)
        if (std::isfinite(v) && (!log || v > 0)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!std::isfinite(lo)) lo = log ? 1 : 0, hi = log ? 10 : 1;
    if (log) {
        a.lo = std::pow(10.0, std::floor(std::log10(lo)));
        a.hi = std::pow(10.0, std::ceil(std::log10(hi)));
        if (a.hi <= a.lo) a.hi = a.lo * 10;
    } else {
        const double m = hi > lo ? 0.05 * (hi - lo) : 1.0;
        a.lo = std::min(0.0, lo - m);
        a.hi = hi + m;
    }
    return a;
}

} // namespace

std::string svgLineChart(const LineChart& c) {
    constexpr double W = 760, H = 460, left = 80, right = 560, top = 40, bottom = 400;
    std::vector<double> xs, ys;
    for (const ChartSeries& s : c.series) {
        xs.insert(xs.end(), s.x.begin(), s.x.end());
        ys.insert(ys.end(), s.y.begin(), s.y.end());
    }
    ys.insert(ys.end(), c.yMarks.begin(), c.yMarks.end());
    const Axis ax = axisOver(xs, c.logX), ay = axisOver(ys, c.logY);
    std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + number(W) + "\" height=\"" + number(H) +
                      "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
                      "fill=\"white\"/>\n";
    svg += "<text x=\"" + number(W / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + escape(c.title) +
           "</text>\n";
    for (double t : ax.ticks()) {
        const double x = ax.map(t, left, right);
        svg += "<line x1=\"" + number(x) + "\" y1=\"" + number(top) + "\" x2=\"" + number(x) + "\" y2=\"" +
               number(bottom) + "\" stroke=\"#ddd\"/><text x=\"" + number(x) + "\" y=\"" + number(bottom + 16) +
               "\" text-anchor=\"middle\">" + number(t) + "</text>\n";
    }
    for (double t : ay.ticks()) {
        const double y = ay.map(t, bottom, top);
        svg += "<line x1=\"" + number(left) + "\" y1=\"" + number(y) + "\" x2=\"" + number(right) + "\" y2=\"" +
               number(y) + "\" stroke=\"#ddd\"/><text x=\"" + number(left - 6) + "\" y=\"" + number(y + 4) +
               "\" text-anchor=\"end\">" + number(t) + "</text>\n";
    }
    for (double m : c.yMarks) {
        if (c.logY && m <= 0) continue;
        const double y = ay.map(m, bottom, top);
        svg += "<line x1=\"" + number(left) + "\" y1=\"" + number(y) + "\" x2=\"" + number(right) + "\" y2=\"" +
               number(y) + "\" stroke=\"#888\" stroke-dasharray=\"2,3\"/>\n";
    }
    svg += "<rect x=\"" + number(left) + "\" y=\"" + number(top) + "\" width=\"" + number(right - left) +
           "\" height=\"" + number(bottom - top) + "\" fill=\"none\" stroke=\"black\"/>\n";
    svg += "<text x=\"" + number((left + right) / 2) + "\" y=\"" + number(bottom + 36) + "\" text-anchor=\"middle\">" +
           escape(c.xLabel) + "</text>\n";
    svg += "<text transform=\"translate(18," + number((top + bottom) / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
           escape(c.yLabel) + "</text>\n";
    for (size_t i = 0; i < c.series.size(); ++i) {
        const ChartSeries& s = c.series[i];
        const std::string colour = kColours[i % std::size(kColours)];
        std::string points;
        for (size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
            if ((c.logX && s.x[k] <= 0) || (c.logY && s.y[k] <= 0) || !std::isfinite(s.x[k]) || !std::isfinite(s.y[k]))
                continue;
            const double x = ax.map(s.x[k], left, right), y = ay.map(s.y[k], bottom, top);
            points += number(x) + "," + number(y) + " ";
            svg += "<circle cx=\"" + number(x) + "\" cy=\"" + number(y) + "\" r=\"2.5\" fill=\"" + colour + "\"/>\n";
        }
        svg += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.6\"" +
               (s.dashed ? " stroke-dasharray=\"6,3\"" : "") + " points=\"" + points + "\"/>\n";
        const double ly = top + 8 + 18 * double(i);
        svg += "<line x1=\"" + number(right + 14) + "\" y1=\"" + number(ly) + "\" x2=\"" + number(right + 38) +
               "\" y2=\"" + number(ly) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"" +
               (s.dashed ? " stroke-dasharray=\"6,3\"" : "") + "/><text x=\"" + number(right + 44) + "\" y=\"" +
               number(ly + 4) + "\">" + escape(s.name) + "</text>\n";
    }
    return svg + "</svg>\n";
}

std::string svgBarChart(const BarChart& c) {
    constexpr double W = 760, left = 300, right = 640, top = 40, rowH = 22;
    const double H = top + rowH * double(c.bars.size()) + 50;
    std::vector<double> values;
    for (const ChartBar& b : c.bars)
        values.push_back(b.value);
    Axis a = axisOver(values, c.logScale);
    if (!c.logScale) a.lo = 0;
    std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + number(W) + "\" height=\"" + number(H) +
                      "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
                      "fill=\"white\"/>\n";
    svg += "<text x=\"" + number(W / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + escape(c.title) +
           "</text>\n";
    const double bottom = top + rowH * double(c.bars.size());
    for (double t : a.ticks()) {
        const double x = a.map(std::max(t, a.lo), left, right);
        svg += "<line x1=\"" + number(x) + "\" y1=\"" + number(top) + "\" x2=\"" + number(x) + "\" y2=\"" +
               number(bottom) + "\" stroke=\"#ddd\"/><text x=\"" + number(x) + "\" y=\"" + number(bottom + 16) +
               "\" text-anchor=\"middle\">" + number(t) + "</text>\n";
    }
    svg += "<text x=\"" + number((left + right) / 2) + "\" y=\"" + number(bottom + 36) + "\" text-anchor=\"middle\">" +
           escape(c.unit) + "</text>\n";
    for (size_t i = 0; i < c.bars.size(); ++i) {
        const ChartBar& b = c.bars[i];
        const double y = top + rowH * double(i);
        const bool drawable = std::isfinite(b.value) && (!c.logScale || b.value > 0);
        const double x1 = drawable ? a.map(std::clamp(b.value, a.lo, a.hi), left, right) : left;
        svg += "<text x=\"" + number(left - 8) + "\" y=\"" + number(y + 15) + "\" text-anchor=\"end\">" +
               escape(b.label) + "</text>\n";
        if (drawable)
            svg += "<rect x=\"" + number(left) + "\" y=\"" + number(y + 4) + "\" width=\"" + number(x1 - left) +
                   "\" height=\"" + number(rowH - 8) + "\" fill=\"" + kColours[i % std::size(kColours)] + "\"/>\n";
        svg += "<text x=\"" + number(x1 + 6) + "\" y=\"" + number(y + 15) + "\">" + escape(b.note) + "</text>\n";
    }
    return svg + "</svg>\n";
}

} // namespace penumbra::bench
