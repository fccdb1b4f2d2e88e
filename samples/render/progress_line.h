// penumbra-render's progress line on standard error: samples done of the total, elapsed and
// estimated remaining time, rewritten in place a few times a second on a terminal (a line a
// second where standard error is not one and --progress asked), from a render past about a
// second; then one summary line. Ctrl+C (SIGINT) asks the render to stop.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "penumbra/renderer.h"

namespace penumbra::cli {

class ProgressLine {
public:
    // `show`: print at all (false: only Ctrl+C is heard); `terminal`: rewrite one line in
    // place rather than print a line per update.
    ProgressLine(std::FILE* out, bool show, bool terminal) : m_out(out), m_show(show), m_terminal(terminal) {}

    // The callback for Renderer::render: false once Ctrl+C was pressed.
    ProgressCallback callback();
    // After the render, when a progress line was shown: the line being rewritten goes, and
    // `summary` (unless empty) takes its place.
    void finish(const std::string& summary);

    // Ctrl+C sets a flag the callback reads; a second Ctrl+C ends the program as usual.
    static void catchInterrupt();
    static bool interrupted();

    // "3.2 s", "2 min 05 s", "1 h 02 min": a duration for people.
    static std::string duration(double seconds);

private:
    bool update(const RenderProgress& p);
    std::FILE* m_out;
    bool m_show, m_terminal;
    bool m_shown = false;        // something was printed
    double m_lastPrintMs = -1e9; // when the line was last printed (the call's clock)
    uint32_t m_firstDone = 0;    // the first report's samples and time: the rate counts from it
    double m_firstMs = 0.0;
};

} // namespace penumbra::cli
