// penumbra-render's progress line (progress_line.h).
#include "progress_line.h"

#include <atomic>
#include <cmath>
#include <csignal>

namespace penumbra::cli {

namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void onInterrupt(int) {
    g_interrupted.store(true);
    std::signal(SIGINT, SIG_DFL); // a second Ctrl+C ends the program
}

constexpr double kFirstShowMs = 1000.0;    // renders shorter than this show no line
constexpr double kTerminalEveryMs = 200.0; // a few times a second on a terminal
constexpr double kLogEveryMs = 1000.0;     // a line a second elsewhere

} // namespace

void ProgressLine::catchInterrupt() {
    std::signal(SIGINT, onInterrupt);
}

bool ProgressLine::interrupted() {
    return g_interrupted.load();
}

std::string ProgressLine::duration(double seconds) {
    char buf[48];
    if (!std::isfinite(seconds) || seconds < 0.0) return "?";
    if (seconds < 60.0) {
        std::snprintf(buf, sizeof buf, "%.1f s", seconds);
    } else if (seconds < 3600.0) {
        const long s = std::lround(seconds);
        std::snprintf(buf, sizeof buf, "%ld min %02ld s", s / 60, s % 60);
    } else {
        const long m = std::lround(seconds / 60.0);
        std::snprintf(buf, sizeof buf, "%ld h %02ld min", m / 60, m % 60);
    }
    return buf;
}

ProgressCallback ProgressLine::callback() {
    return [this](const RenderProgress& p) { return update(p); };
}

bool ProgressLine::update(const RenderProgress& p) {
    if (g_interrupted.load()) return false;
    if (!m_show || p.samplesTotal == 0) return true;
    if (m_firstDone == 0 && p.samplesDone > 0) {
        m_firstDone = p.samplesDone;
        m_firstMs = p.elapsedMs;
    }
    if (p.elapsedMs < kFirstShowMs) return true;
    const bool last = p.samplesDone == p.samplesTotal;
    if (!last && p.elapsedMs - m_lastPrintMs < (m_terminal ? kTerminalEveryMs : kLogEveryMs)) return true;
    m_lastPrintMs = p.elapsedMs;
    const double elapsed = p.elapsedMs / 1000.0;
    // The rate since the first report (the time before it went to loading and pipeline
    // compilation too): "?" until there is a second one.
    const bool sinceFirst = p.samplesDone > m_firstDone;
    const double rate = sinceFirst ? (p.samplesDone - m_firstDone) / (p.elapsedMs - m_firstMs) * 1000.0 : 0.0;
    const double left = last ? 0.0 : sinceFirst ? (p.samplesTotal - p.samplesDone) / rate : NAN;
    const double percent = 100.0 * p.samplesDone / p.samplesTotal;
    std::fprintf(m_out, "%spenumbra-render: %u/%u samples %3.0f%%, %s elapsed, %s left%s", m_terminal ? "\r" : "",
                 p.samplesDone, p.samplesTotal, percent, duration(elapsed).c_str(), duration(left).c_str(),
                 m_terminal ? "\x1b[K" : "\n");
    std::fflush(m_out);
    m_shown = true;
    return true;
}

void ProgressLine::finish(const std::string& summary) {
    if (!m_shown) return;
    if (m_terminal) std::fputs("\r\x1b[K", m_out); // the line that was being rewritten goes
    if (!summary.empty()) std::fprintf(m_out, "%s\n", summary.c_str());
    std::fflush(m_out);
}

} // namespace penumbra::cli
