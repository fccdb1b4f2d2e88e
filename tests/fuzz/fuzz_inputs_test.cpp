// Every committed fuzz input, the seed corpora (tests/fuzz/corpus/<target>/) and the fixed
// findings (tests/fuzz/regressions/<target>/), through the loader its fuzz target feeds and
// the same way (fuzz_support.h), and the damaged EXR and Radiance HDR files of tests/data,
// in the normal build: no crash, success or one clean error
// line, under 5 s and under 1 GiB of peak RSS growth each. Each file runs in a forked child,
// so a crash is reported rather than suffered and the peak RSS is the child's own: its
// getrusage(RUSAGE_SELF).ru_maxrss just before the load and just after.
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz_support.h"

namespace fs = std::filesystem;

namespace {

constexpr double kMaxSeconds = 5.0;
constexpr long kMaxRssGrowthKib = 1024 * 1024; // 1 GiB
constexpr int kHardLimitMs = 60 * 1000;        // a child still running then is killed

enum class Loader { Gltf, Exr, Hdr };

struct Input {
    fs::path path;
    std::string relative; // to tests/fuzz, for messages
    Loader loader = Loader::Gltf;
    std::string testName; // the relative path with every other character as '_', unique
};

// tests/fuzz/{corpus,regressions}/{gltf,exr}/*, then the damaged EXR and HDR files of
// tests/data (and the damaged EXR files of the shared asset folder beside the checkout,
// where there is one), in path order;
// notes (README*, LICENSE*, dot files) are not inputs.
std::vector<Input> findInputs() {
    std::vector<Input> inputs;
    const fs::path root = PENUMBRA_FUZZ_DIR;
    std::vector<std::pair<fs::path, Loader>> dirs;
    for (const char* set : {"corpus", "regressions"})
        for (const auto& [folder, loader] : {std::pair{"gltf", Loader::Gltf}, std::pair{"exr", Loader::Exr}})
            dirs.emplace_back(root / set / folder, loader);
    dirs.emplace_back(root / ".." / "data" / "damaged-exr", Loader::Exr);
    dirs.emplace_back(root / ".." / "data" / "damaged-hdr", Loader::Hdr);
    dirs.emplace_back(root / ".." / ".." / ".." / "shared" / "assets" / "damaged-exr", Loader::Exr);
    for (const auto& [dir, loader] : dirs) {
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) continue;
        for (const auto& e : fs::directory_iterator(dir)) {
            const std::string name = e.path().filename().string();
            if (!e.is_regular_file() || name[0] == '.' || name.rfind("README", 0) == 0 || name.rfind("LICENSE", 0) == 0)
                continue;
            inputs.push_back({e.path(), fs::relative(e.path(), root).string(), loader});
        }
    }
    std::sort(inputs.begin(), inputs.end(), [](const Input& a, const Input& b) { return a.path < b.path; });
    std::vector<std::string> taken;
    for (Input& in : inputs) {
        std::string name = in.relative;
        for (char& c : name)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        in.testName = name;
        for (int n = 2; std::find(taken.begin(), taken.end(), in.testName) != taken.end(); ++n)
            in.testName = name + "_" + std::to_string(n);
        taken.push_back(in.testName);
    }
    return inputs;
}

// What the child reports through its pipe: this header, then the message bytes.
struct Report {
    uint8_t status = 0; // 0 loaded, 1 error, 2 an exception escaped the loader
    double seconds = 0;
    long rssBeforeKib = 0, rssPeakKib = 0;
    uint64_t messageSize = 0;
};

struct Outcome {
    bool finished = false; // the child reported and exited normally
    std::string problem;   // why not, when it did not
    Report report;
    std::string message;
};

long maxRssKib() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

void writeAll(int fd, const void* data, size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = write(fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) _exit(3);
        p += n;
        size -= size_t(n);
    }
}

// In the child: read the bytes, load them as the fuzz target does, report, _exit (no gtest
// or atexit teardown in the child).
[[noreturn]] void child(const Input& in, int fd) {
    std::ifstream file(in.path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(file)), {});
    const fs::path dir = penumbra::fuzz::makeScratchDir();
    const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
    Report r;
    std::string message;
    r.rssBeforeKib = maxRssKib();
    const auto start = std::chrono::steady_clock::now();
    try {
        auto result = in.loader == Loader::Gltf  ? penumbra::fuzz::loadGltfInput(dir, data, bytes.size())
                      : in.loader == Loader::Exr ? penumbra::fuzz::loadExrInput(dir, data, bytes.size())
                                                 : penumbra::fuzz::loadHdrInput(dir, data, bytes.size());
        r.status = result ? 0 : 1;
        if (!result) message = result.error().message;
    } catch (const std::exception& e) {
        r.status = 2;
        message = e.what();
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.rssPeakKib = maxRssKib();
    penumbra::fuzz::removeScratchDir(dir);
    r.messageSize = message.size();
    writeAll(fd, &r, sizeof(r));
    writeAll(fd, message.data(), message.size());
    _exit(0);
}

Outcome runInChild(const Input& in) {
    Outcome out;
    int fds[2];
    if (pipe(fds) != 0) {
        out.problem = std::string("pipe: ") + std::strerror(errno);
        return out;
    }
    const pid_t pid = fork();
    if (pid < 0) {
        out.problem = std::string("fork: ") + std::strerror(errno);
        return out;
    }
    if (pid == 0) {
        close(fds[0]);
        child(in, fds[1]);
    }
    close(fds[1]);
    std::string received;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kHardLimitMs);
    bool killed = false;
    for (;;) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        pollfd p{fds[0], POLLIN, 0};
        const int ready = poll(&p, 1, int(std::max<int64_t>(0, left.count())));
        if (ready < 0 && errno == EINTR) continue;
        if (ready <= 0) {
            kill(pid, SIGKILL);
            killed = true;
            break;
        }
        char buffer[4096];
        const ssize_t n = read(fds[0], buffer, sizeof(buffer));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        received.append(buffer, size_t(n));
    }
    close(fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (killed) {
        out.problem = "still running after " + std::to_string(kHardLimitMs / 1000) + " s (killed)";
    } else if (WIFSIGNALED(status)) {
        out.problem = std::string("crashed: ") + strsignal(WTERMSIG(status));
    } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        out.problem = "exited with status " + std::to_string(WEXITSTATUS(status)) + " (a sanitizer report?)";
    } else if (received.size() < sizeof(Report)) {
        out.problem = "reported nothing";
    } else {
        std::memcpy(&out.report, received.data(), sizeof(Report));
        out.message = received.substr(sizeof(Report));
        out.finished = out.message.size() == out.report.messageSize;
        if (!out.finished) out.problem = "its report was cut short";
    }
    return out;
}

// gtest names the parameter in test lists (ctest's too): the path, not its bytes.
void PrintTo(const Input& in, std::ostream* os) {
    *os << in.relative;
}

class FuzzInput : public testing::TestWithParam<Input> {};

TEST_P(FuzzInput, CleanAndBounded) {
    const Input& in = GetParam();
    const Outcome out = runInChild(in);
    ASSERT_TRUE(out.finished) << in.relative << ": " << out.problem;
    const Report& r = out.report;
    const long growth = r.rssPeakKib - r.rssBeforeKib;
    std::printf("%.4f s  +%ld KiB  %s: %s\n", r.seconds, growth, in.relative.c_str(),
                r.status == 0 ? "loaded" : out.message.c_str());
    EXPECT_NE(r.status, 2) << in.relative << ": an exception escaped the loader: " << out.message;
    if (r.status == 1) {
        const std::string why = penumbra::fuzz::errorContractViolation(out.message);
        EXPECT_TRUE(why.empty()) << in.relative << ": " << why << ": " << out.message;
    }
    EXPECT_LT(r.seconds, kMaxSeconds) << in.relative;
    EXPECT_LT(growth, kMaxRssGrowthKib) << in.relative << ": peak RSS grew by " << growth << " KiB";
}

std::string testName(const testing::TestParamInfo<Input>& param) {
    return param.param.testName;
}

INSTANTIATE_TEST_SUITE_P(Committed, FuzzInput, testing::ValuesIn(findInputs()), testName);

// A wrong PENUMBRA_FUZZ_DIR would otherwise pass by testing nothing.
TEST(FuzzInputs, EveryTargetHasSeeds) {
    size_t gltf = 0, exr = 0;
    for (const Input& in : findInputs())
        if (in.relative.rfind("corpus/", 0) == 0) ++(in.loader == Loader::Gltf ? gltf : exr);
    EXPECT_GT(gltf, 0u) << PENUMBRA_FUZZ_DIR;
    EXPECT_GT(exr, 0u) << PENUMBRA_FUZZ_DIR;
    size_t hdr = 0;
    for (const Input& in : findInputs())
        hdr += in.loader == Loader::Hdr;
    EXPECT_GT(hdr, 0u) << PENUMBRA_FUZZ_DIR << "/../data/damaged-hdr";
}

} // namespace
