// penumbra-viewer's loop (viewer.h). Per frame: events and drops; the swapchain recreated
// when the window changed; acquire; Penumbra renders into the acquired image (waiting for the
// acquire, signalling `rendered`); the overlay's render pass draws over it (or over black when
// the frame could not be rendered), optionally after copying the image out for a screenshot;
// present. Two frames in flight in raster quality (--frames-in-flight): Penumbra's submit of
// frame N+1 returns without waiting, so its recording, the panel and the events of N+1 run on
// the CPU while the device renders frame N; frame N's output (the panel's figures, the metered
// exposure) is waited for after N+1 is submitted. Each of the two frame slots has its own
// command buffer, fence and semaphores, reused once its fence says the frame two back is done.
// Slow frames, screenshots, a focus by pixel and the other qualities keep one frame in flight:
// submitted, waited for, and the overlay's fence waited for before the next frame.
#include "viewer.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include "camera_control.h"
#include "overlay.h"
#include "penumbra/gltf.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"
#include "penumbra/vulkan_host.h"
#include "swapchain.h"

namespace penumbra::viewer {

namespace {

constexpr const char* kProgram = "penumbra-viewer";

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

const char* formatName(VkFormat f) {
    switch (f) {
    case VK_FORMAT_B8G8R8A8_SRGB: return "B8G8R8A8_SRGB";
    case VK_FORMAT_B8G8R8A8_UNORM: return "B8G8R8A8_UNORM";
    case VK_FORMAT_R8G8B8A8_SRGB: return "R8G8B8A8_SRGB";
    case VK_FORMAT_R8G8B8A8_UNORM: return "R8G8B8A8_UNORM";
    default: return "another format";
    }
}

const char* presentModeName(VkPresentModeKHR m) {
    switch (m) {
    case VK_PRESENT_MODE_FIFO_KHR: return "fifo (vsync)";
    case VK_PRESENT_MODE_IMMEDIATE_KHR: return "immediate";
    case VK_PRESENT_MODE_MAILBOX_KHR: return "mailbox";
    default: return "other";
    }
}

// A host-visible buffer the screenshot copies the swapchain image into.
struct ReadbackBuffer {
    VkDevice device = VK_NULL_HANDLE;
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
    VkDeviceSize size = 0;

    Result<void> ensure(const WindowDevice& d, VkDeviceSize bytes) {
        if (size >= bytes) return {};
        release();
        device = d.device();
        VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        bi.size = bytes;
        bi.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
        VIEWER_VK(vkCreateBuffer(device, &bi, nullptr, &buffer), "vkCreateBuffer (screenshot)");
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(device, buffer, &req);
        VkPhysicalDeviceMemoryProperties props;
        vkGetPhysicalDeviceMemoryProperties(d.physicalDevice(), &props);
        const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        uint32_t type = UINT32_MAX;
        for (uint32_t i = 0; i < props.memoryTypeCount && type == UINT32_MAX; ++i)
            if ((req.memoryTypeBits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) type = i;
        if (type == UINT32_MAX) return unsupported("no host-visible coherent memory for the screenshot");
        VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = type;
        VIEWER_VK(vkAllocateMemory(device, &ai, nullptr, &memory), "vkAllocateMemory (screenshot)");
        VIEWER_VK(vkBindBufferMemory(device, buffer, memory, 0), "vkBindBufferMemory");
        VIEWER_VK(vkMapMemory(device, memory, 0, VK_WHOLE_SIZE, 0, &mapped), "vkMapMemory");
        size = bytes;
        return {};
    }
    void release() {
        if (buffer) vkDestroyBuffer(device, buffer, nullptr);
        if (memory) vkFreeMemory(device, memory, nullptr);
        buffer = VK_NULL_HANDLE, memory = VK_NULL_HANDLE, mapped = nullptr, size = 0;
    }
};

class App {
public:
    explicit App(const ViewerOptions& o) : m_o(o), m_settings(o.render.settings) {
        // --exposure auto: the panel's adapting exposure, which meters every frame (below).
        if (m_settings.exposureMode == ExposureMode::Auto)
            m_overlay.adaptExposure = true, m_settings.exposureMode = ExposureMode::Manual;
    }
    ~App();
    Result<void> start();
    Result<void> run();

private:
    Result<void> createFrameObjects();
    Result<void> recreateSwapchain();
    Result<void> initImGui();
    void shutdownImGui();
    Result<std::string> loadScene(const std::string& path);
    Result<void> applyEnvironmentSliders();
    void report(const std::string& line, bool error);
    void handleDrops();
    void handleInput(double seconds);
    Result<void> frame(uint32_t index, bool screenshot, const std::string& screenshotPath);
    bool retire();        // waits for the oldest frame in flight and takes its output; false: it failed
    Result<void> drain(); // every frame's work finished and its output taken
    void adaptExposure();
    Result<void> writeScreenshot(const std::string& path, const RenderOutput& out);
    Result<void> resizeWindow(const std::string& size);

    static void onDrop(GLFWwindow* w, int count, const char** paths);
    static void onScroll(GLFWwindow* w, double, double dy);
    static void onKey(GLFWwindow* w, int key, int, int action, int mods);

    ViewerOptions m_o;
    GLFWwindow* m_window = nullptr;
    std::unique_ptr<WindowDevice> m_device;
    Swapchain m_swapchain;
    VkFormat m_imguiFormat = VK_FORMAT_UNDEFINED;
    VkDescriptorPool m_imguiPool = VK_NULL_HANDLE;
    bool m_imguiGlfw = false;
    VkCommandPool m_pool = VK_NULL_HANDLE;
    // What one frame in flight uses: the overlay's command buffer and fence (`submitted`: the
    // fence is still to be waited for), the acquire's and Penumbra's semaphores.
    struct FrameObjects {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        VkSemaphore acquired = VK_NULL_HANDLE, rendered = VK_NULL_HANDLE;
        bool submitted = false;
    };
    std::array<FrameObjects, Renderer::kMaxFramesInFlight> m_frames;
    uint32_t m_slot = 0; // m_frames' slot of the frame being made
    Result<void> waitForSlot(FrameObjects& f);
    // A frame Penumbra has been given and whose output is not taken yet.
    struct Pending {
        FrameTicket ticket;
        double submitMs = 0.0; // Penumbra's submit call
        bool focusAt = false;  // its settings focused by pixel: the distance it resolved stays
        uint32_t spp = 0;
    };
    std::deque<Pending> m_pending;
    double m_msPerSample = -1.0; // Penumbra's time per sample in the last frame (< 0: none yet)
    uint32_t m_overlapped = 0;   // frames submitted while the frame before was still in flight
    ReadbackBuffer m_readback;
    bool m_recreate = false;

    std::optional<Renderer> m_renderer;
    Scene m_scene;
    std::string m_sceneName;
    std::optional<PreparedScene> m_prepared;
    RenderSettings m_settings;
    CameraControl m_camera;
    float m_radius = 1.0f;
    std::optional<RenderOutput> m_last;
    std::string m_lastError;
    std::deque<std::string> m_messages;
    OverlayState m_overlay;
    std::vector<std::string> m_dropped;
    float m_scroll = 0.0f;
    std::vector<int> m_keys; // pressed this frame
    glm::dvec2 m_cursor{0.0};
    bool m_leftWasDown = false;
    bool m_showOverlay = true;
    bool m_screenshotRequested = false;
    uint32_t m_screenshots = 0;
    uint32_t m_preparations = 0; // scenes prepared (loads and drops; never a slider)
    std::deque<double> m_frameMs, m_renderMs;
    std::vector<double> m_allFrameMs, m_allRenderMs;
    // Adapting exposure: whether m_settings.exposure follows a metered frame yet, and when the
    // last one was.
    bool m_exposureAdapted = false;
    std::chrono::steady_clock::time_point m_lastMetered;
};

App::~App() {
    if (m_device) vkDeviceWaitIdle(m_device->device());
    m_pending.clear();  // their outputs go with the Renderer
    m_prepared.reset(); // Penumbra's objects before the device they live on
    m_renderer.reset();
    shutdownImGui();
    if (m_imguiGlfw) ImGui_ImplGlfw_Shutdown();
    if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
    if (m_device) {
        VkDevice d = m_device->device();
        m_readback.release();
        if (m_imguiPool) vkDestroyDescriptorPool(d, m_imguiPool, nullptr);
        for (FrameObjects& f : m_frames) {
            if (f.fence) vkDestroyFence(d, f.fence, nullptr);
            if (f.acquired) vkDestroySemaphore(d, f.acquired, nullptr);
            if (f.rendered) vkDestroySemaphore(d, f.rendered, nullptr);
        }
        if (m_pool) vkDestroyCommandPool(d, m_pool, nullptr);
        m_swapchain.destroy();
    }
    m_device.reset();
    if (m_window) glfwDestroyWindow(m_window);
    glfwTerminate();
}

void App::report(const std::string& line, bool error) {
    std::fprintf(stderr, "%s: %s\n", kProgram, line.c_str());
    m_messages.push_back((error ? "error: " : "") + line);
    while (m_messages.size() > 8)
        m_messages.pop_front();
}

Result<void> App::start() {
    glfwSetErrorCallback(
        [](int code, const char* text) { std::fprintf(stderr, "%s: GLFW %d: %s\n", kProgram, code, text); });
    if (!glfwInit()) return unsupported("GLFW could not start (no display? run under xvfb-run)");
    if (!glfwVulkanSupported()) return unsupported("GLFW finds no Vulkan loader or window-system support");
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    const RenderSettings& s = m_o.render.settings;
    m_window = glfwCreateWindow(int(s.width), int(s.height), kProgram, nullptr, nullptr);
    if (!m_window) return unsupported("GLFW could not create a window");
    glfwSetWindowUserPointer(m_window, this);
    // Before ImGui's: its GLFW backend calls these after its own.
    glfwSetDropCallback(m_window, onDrop);
    glfwSetScrollCallback(m_window, onScroll);
    glfwSetKeyCallback(m_window, onKey);

    WindowDeviceOptions wo;
    wo.validation = m_o.render.validation || [] {
        const char* v = std::getenv("PENUMBRA_VALIDATION");
        return v && *v && std::strcmp(v, "0") != 0;
    }();
    wo.device = !m_o.render.device.empty()       ? m_o.render.device
                : std::getenv("PENUMBRA_DEVICE") ? std::getenv("PENUMBRA_DEVICE")
                                                 : "";
    PENUMBRA_ASSIGN(m_device, WindowDevice::create(m_window, wo));
    PENUMBRA_ASSIGN(m_renderer, Renderer::createOnHostDevice(m_device->host()));
    PENUMBRA_TRY(createFrameObjects());
    PENUMBRA_TRY(recreateSwapchain());

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr; // no imgui.ini left behind
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForVulkan(m_window, true)) return renderFailure("ImGui's GLFW backend did not start");
    m_imguiGlfw = true;
    PENUMBRA_TRY(initImGui());

    m_showOverlay = m_o.overlay;
    PENUMBRA_TRY(loadScene(m_o.render.scene));
    if (m_o.fly) m_camera.setMode(CameraControl::Mode::Fly);
    return {};
}

Result<void> App::createFrameObjects() {
    VkDevice d = m_device->device();
    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = m_device->queueFamily();
    VIEWER_VK(vkCreateCommandPool(d, &pi, nullptr, &m_pool), "vkCreateCommandPool");
    for (FrameObjects& f : m_frames) {
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = m_pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        VIEWER_VK(vkAllocateCommandBuffers(d, &ai, &f.cmd), "vkAllocateCommandBuffers");
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VIEWER_VK(vkCreateFence(d, &fi, nullptr, &f.fence), "vkCreateFence");
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VIEWER_VK(vkCreateSemaphore(d, &si, nullptr, &f.acquired), "vkCreateSemaphore");
        VIEWER_VK(vkCreateSemaphore(d, &si, nullptr, &f.rendered), "vkCreateSemaphore");
    }
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    dp.maxSets = 16;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = sizes;
    VIEWER_VK(vkCreateDescriptorPool(d, &dp, nullptr, &m_imguiPool), "vkCreateDescriptorPool");
    return {};
}

// The swapchain for the window's size and the encoding's format; the format is checked once,
// from what was created: _SRGB exactly when the encoding is srgb-framebuffer.
Result<void> App::recreateSwapchain() {
    int w = 0, h = 0;
    glfwGetFramebufferSize(m_window, &w, &h);
    PENUMBRA_TRY(drain());
    vkDeviceWaitIdle(m_device->device());
    Swapchain::Options so;
    so.width = uint32_t(w), so.height = uint32_t(h);
    so.srgb = m_settings.encoding == OutputEncoding::SrgbFramebuffer;
    so.vsync = m_o.vsync;
    PENUMBRA_TRY(m_swapchain.create(*m_device, so));
    const VkFormat f = m_swapchain.format();
    const bool srgb = f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_R8G8B8A8_SRGB;
    if (srgb != so.srgb)
        return renderFailure(std::string("the swapchain was created as ") + formatName(f) + " for output encoding " +
                             std::string(toString(m_settings.encoding)));
    m_recreate = false;
    if (m_imguiFormat != VK_FORMAT_UNDEFINED && m_imguiFormat != f) {
        shutdownImGui(); // its pipeline belongs to the old format's render pass
        PENUMBRA_TRY(initImGui());
    } else if (m_imguiFormat != VK_FORMAT_UNDEFINED) {
        ImGui_ImplVulkan_SetMinImageCount(std::max(2u, m_swapchain.imageCount()));
    }
    return {};
}

Result<void> App::initImGui() {
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = m_device->instance();
    info.PhysicalDevice = m_device->physicalDevice();
    info.Device = m_device->device();
    info.QueueFamily = m_device->queueFamily();
    info.Queue = m_device->queue();
    info.DescriptorPool = m_imguiPool;
    info.MinImageCount = std::max(2u, m_swapchain.imageCount());
    info.ImageCount = std::max(2u, m_swapchain.imageCount());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    if (!ImGui_ImplVulkan_Init(&info, m_swapchain.loadPass()))
        return renderFailure("ImGui's Vulkan backend did not start");
    m_imguiFormat = m_swapchain.format();
    // The font atlas, uploaded once (the frames are drained: the first slot is free).
    FrameObjects& f = m_frames[0];
    PENUMBRA_TRY(waitForSlot(f));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VIEWER_VK(vkBeginCommandBuffer(f.cmd, &bi), "vkBeginCommandBuffer");
    ImGui_ImplVulkan_CreateFontsTexture(f.cmd);
    VIEWER_VK(vkEndCommandBuffer(f.cmd), "vkEndCommandBuffer");
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &f.cmd;
    VIEWER_VK(vkQueueSubmit(m_device->queue(), 1, &si, f.fence), "vkQueueSubmit (fonts)");
    f.submitted = true;
    PENUMBRA_TRY(waitForSlot(f));
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    return {};
}

void App::shutdownImGui() {
    if (m_imguiFormat == VK_FORMAT_UNDEFINED) return;
    vkDeviceWaitIdle(m_device->device());
    ImGui_ImplVulkan_Shutdown();
    m_imguiFormat = VK_FORMAT_UNDEFINED;
}

// Loads a scene (empty path: the demo) or, for .exr and .hdr, an environment for the current
// one; on failure the current scene stays. Returns the line that reports what was loaded.
Result<std::string> App::loadScene(const std::string& path) {
    const std::string ext = lower(std::filesystem::path(path).extension().string());
    const bool environment = ext == ".exr" || ext == ".hdr";
    std::string loaded = path;
    Scene next;
    if (environment) {
        auto map = loadLatLongMap(path, m_o.render.envLimits);
        PENUMBRA_TRY(map);
        if (!map->note().empty()) report(map->note(), false);
        loaded = map->summary();
        next = m_scene;
        next.environment = map->environment;
        m_o.render.envFile = path; // later scenes keep it, as --env would
        m_o.render.envColor.reset(), m_o.render.envSky = false, m_o.render.noEnv = false;
    } else if (path.empty() || ext == ".gltf" || ext == ".glb") {
        auto scene = path.empty() ? Result<Scene>(makeDemoScene()) : loadGltf(path, m_o.render.gltfLimits);
        PENUMBRA_TRY(scene);
        next = std::move(*scene);
        PENUMBRA_TRY(cli::applyEnvironmentOptions(m_o.render, next.environment, kProgram));
    } else {
        return badInput(path + ": not a scene or environment (.gltf, .glb, .exr or .hdr)");
    }
    const bool newScene = !environment;
    PENUMBRA_TRY(drain()); // the frames of the scene before end with it
    PENUMBRA_ASSIGN(m_prepared, m_renderer->prepare(next));
    ++m_preparations;
    m_scene = std::move(next);
    m_settings.environmentIntensity.reset(), m_settings.environmentRotation.reset(); // the new scene's own
    if (newScene) {
        m_sceneName = path.empty() ? "demo scene" : std::filesystem::path(path).filename().string();
        const Bounds b = sceneBounds(m_scene);
        m_radius = b.empty ? 1.0f : 0.5f * glm::length(b.max - b.min);
        const uint32_t c = std::min<uint32_t>(m_settings.camera, uint32_t(m_scene.cameras.size() - 1));
        m_camera.reset(m_scene.cameras[c], m_radius);
        m_settings.apertureRadius = m_o.render.settings.apertureRadius;
        m_settings.focusDistance = m_o.render.settings.focusDistance;
    }
    m_overlay.envIntensity = m_scene.environment.intensity;
    m_overlay.envRotation = m_scene.environment.rotationDegrees;
    m_overlay.hasEnvironment = m_scene.environment.kind != EnvironmentKind::None;
    m_last.reset();
    return loaded;
}

// The panel's environment intensity and rotation, as render settings: the prepared scene
// stays, only its environment's uniforms and what was made from them are made again.
Result<void> App::applyEnvironmentSliders() {
    if (!(m_overlay.envIntensity >= 0.0f && std::isfinite(m_overlay.envIntensity)) ||
        !std::isfinite(m_overlay.envRotation))
        return badInput("environment: intensity must be finite and >= 0, rotation finite");
    m_settings.environmentIntensity = m_overlay.envIntensity;
    m_settings.environmentRotation = m_overlay.envRotation;
    return {};
}

void App::handleDrops() {
    std::vector<std::string> dropped;
    dropped.swap(m_dropped);
    for (const std::string& path : dropped) {
        if (auto r = loadScene(path); !r)
            report(r.error().message + " (kept " + m_sceneName + ")", true);
        else
            report("loaded " + *r, false);
    }
}

void App::onDrop(GLFWwindow* w, int count, const char** paths) {
    auto* app = static_cast<App*>(glfwGetWindowUserPointer(w));
    for (int i = 0; i < count; ++i)
        app->m_dropped.emplace_back(paths[i]);
}

void App::onScroll(GLFWwindow* w, double, double dy) {
    auto* app = static_cast<App*>(glfwGetWindowUserPointer(w));
    if (!ImGui::GetIO().WantCaptureMouse) app->m_scroll += float(dy);
}

void App::onKey(GLFWwindow* w, int key, int, int action, int) {
    auto* app = static_cast<App*>(glfwGetWindowUserPointer(w));
    if (action == GLFW_PRESS && !ImGui::GetIO().WantCaptureKeyboard) app->m_keys.push_back(key);
}

void App::handleInput(double seconds) {
    const ImGuiIO& io = ImGui::GetIO();
    glm::dvec2 cursor;
    glfwGetCursorPos(m_window, &cursor.x, &cursor.y);
    const glm::vec2 delta = glm::vec2(cursor - m_cursor);
    m_cursor = cursor;
    auto down = [&](int button) { return glfwGetMouseButton(m_window, button) == GLFW_PRESS; };
    auto key = [&](int k) { return !io.WantCaptureKeyboard && glfwGetKey(m_window, k) == GLFW_PRESS; };
    const bool ctrl = key(GLFW_KEY_LEFT_CONTROL) || key(GLFW_KEY_RIGHT_CONTROL);

    for (int k : m_keys) {
        if (k == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(m_window, GLFW_TRUE);
        if (k == GLFW_KEY_F)
            m_camera.setMode(m_camera.mode() == CameraControl::Mode::Fly ? CameraControl::Mode::Orbit
                                                                         : CameraControl::Mode::Fly);
        if (k == GLFW_KEY_HOME) m_camera.reset(framingCamera(m_scene, m_camera.camera().yFov), m_radius);
        if (k == GLFW_KEY_F12) m_screenshotRequested = true;
        if (k == GLFW_KEY_TAB) m_showOverlay = !m_showOverlay;
    }
    m_keys.clear();

    CameraInput in;
    in.seconds = float(seconds);
    in.fast = key(GLFW_KEY_LEFT_SHIFT) || key(GLFW_KEY_RIGHT_SHIFT);
    if (!io.WantCaptureMouse) {
        const bool fly = m_camera.mode() == CameraControl::Mode::Fly;
        if (down(GLFW_MOUSE_BUTTON_LEFT) && !ctrl && !fly) in.rotate = delta;
        if (down(GLFW_MOUSE_BUTTON_RIGHT) && fly) in.rotate = delta;
        if (down(GLFW_MOUSE_BUTTON_MIDDLE)) in.pan = delta;
        // Ctrl+click: focus on the surface under the cursor (framebuffer pixels).
        const bool nowDown = down(GLFW_MOUSE_BUTTON_LEFT);
        if (ctrl && nowDown && !m_leftWasDown) {
            int ww = 1, wh = 1, fw = 1, fh = 1;
            glfwGetWindowSize(m_window, &ww, &wh);
            glfwGetFramebufferSize(m_window, &fw, &fh);
            const glm::vec2 p = glm::vec2(cursor) * glm::vec2(fw, fh) / glm::vec2(std::max(ww, 1), std::max(wh, 1));
            if (p.x >= 0 && p.y >= 0 && p.x < float(fw) && p.y < float(fh)) m_settings.focusAt = glm::uvec2(p);
        }
        m_leftWasDown = nowDown;
    }
    in.zoom = m_scroll;
    m_scroll = 0.0f;
    if (m_camera.mode() == CameraControl::Mode::Fly)
        in.move = {float(key(GLFW_KEY_D)) - float(key(GLFW_KEY_A)), float(key(GLFW_KEY_E)) - float(key(GLFW_KEY_Q)),
                   float(key(GLFW_KEY_W)) - float(key(GLFW_KEY_S))};
    m_camera.update(in);
}

Result<void> App::resizeWindow(const std::string& size) {
    const size_t x = size.find('x');
    uint32_t w = 0, h = 0;
    if (x == std::string::npos || std::from_chars(size.data(), size.data() + x, w).ec != std::errc() ||
        std::from_chars(size.data() + x + 1, size.data() + size.size(), h).ec != std::errc() || !w || !h)
        return badInput("--resize-at: '" + size + "' is not WxH");
    glfwSetWindowSize(m_window, int(w), int(h));
    // The window system answers asynchronously: wait (bounded) until the framebuffer follows.
    const auto t0 = std::chrono::steady_clock::now();
    int fw = 0, fh = 0;
    while (msSince(t0) < 2000.0) {
        glfwPollEvents();
        glfwGetFramebufferSize(m_window, &fw, &fh);
        if (uint32_t(fw) == w && uint32_t(fh) == h) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    m_recreate = true;
    return {};
}

// Moves the exposure toward the last frame's metered EV: the first metered frame sets it, later
// ones by 1 - exp(-dt / adaptSeconds) of the way (exponential smoothing over time, so the
// adaptation takes as long at any frame rate).
void App::adaptExposure() {
    const auto now = std::chrono::steady_clock::now();
    if (!m_overlay.adaptExposure || !m_last || !m_last->exposure.metered) {
        m_exposureAdapted = false;
        return;
    }
    const float target = m_last->exposure.meteredEv;
    const double dt = std::chrono::duration<double>(now - m_lastMetered).count();
    const double k = m_exposureAdapted ? 1.0 - std::exp(-dt / std::max(double(m_overlay.adaptSeconds), 1e-3)) : 1.0;
    m_settings.exposure += float(k) * (target - m_settings.exposure);
    m_exposureAdapted = true;
    m_lastMetered = now;
}

Result<void> App::waitForSlot(FrameObjects& f) {
    if (!f.submitted) return {};
    VIEWER_VK(vkWaitForFences(m_device->device(), 1, &f.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    VIEWER_VK(vkResetFences(m_device->device(), 1, &f.fence), "vkResetFences");
    f.submitted = false;
    return {};
}

bool App::retire() {
    const Pending p = m_pending.front();
    m_pending.pop_front();
    const auto t0 = std::chrono::steady_clock::now();
    auto out = m_renderer->wait(p.ticket);
    const double renderMs = p.submitMs + msSince(t0); // Penumbra's calls: submit and wait
    if (out) {
        if (p.focusAt) { // resolved once: later frames keep the distance, not the pixel
            m_settings.focusDistance = out->focusDistance;
            m_settings.focusAt.reset();
        }
        if (p.spp) m_msPerSample = out->timings.renderMs / double(p.spp);
        m_last = std::move(*out);
        m_lastError.clear();
        adaptExposure();
    } else {
        if (m_lastError != out.error().message) report(out.error().message, true);
        m_lastError = out.error().message;
        m_settings.focusAt.reset();
    }
    m_renderMs.push_back(renderMs);
    m_allRenderMs.push_back(renderMs);
    return out.ok();
}

Result<void> App::drain() {
    while (!m_pending.empty())
        retire();
    for (FrameObjects& f : m_frames)
        PENUMBRA_TRY(waitForSlot(f));
    return {};
}

// One frame into swapchain image `index` (acquired, signalling the slot's `acquired`).
Result<void> App::frame(uint32_t index, bool screenshot, const std::string& screenshotPath) {
    FrameObjects& fo = m_frames[m_slot];
    const VkExtent2D extent = m_swapchain.extent();
    RenderSettings s = m_settings;
    s.width = extent.width, s.height = extent.height;
    s.view = m_camera.camera();
    s.accumulate = true;
    s.readBackRadiance = screenshot; // the EXR of the linear accumulation
    s.readBackGBuffer = false;
    s.quality = qualityForDebugView(s.debugView, s.quality); // one that shows the view (the panel says so)
    if (s.focusAt && (s.focusAt->x >= s.width || s.focusAt->y >= s.height)) s.focusAt.reset();
    // Adapting exposure: every frame metered, shown at the exposure smoothed so far.
    if (m_overlay.adaptExposure) s.exposureMode = ExposureMode::Meter;

    HostImage target;
    target.image = m_swapchain.image(index);
    target.view = m_swapchain.view(index);
    target.format = m_swapchain.format();
    target.width = extent.width, target.height = extent.height;
    target.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    target.newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    target.nextStages = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT; // the panel's pass loads it
    target.nextAccess = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
    target.wait = {{fo.acquired, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT}};
    target.signal = {{fo.rendered, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT}};
    // Two frames in flight for raster frames; one (submitted and waited for, hearing of its
    // samples) for a frame of several samples that may take over half a second (the callback's
    // title then says how far it has got; of one sample it only hears at the end), a screenshot
    // (its output is written at once) and a focus by pixel (the distance it resolves is the next
    // frame's).
    const bool quick = s.spp == 1 || (m_msPerSample >= 0.0 && m_msPerSample * double(s.spp) < 500.0);
    const uint32_t inFlight =
        m_o.framesInFlight > 1 && s.quality == Quality::Raster && quick && !screenshot && !s.focusAt ? 2 : 1;
    const auto t0 = std::chrono::steady_clock::now();
    // A slow frame (many samples, reference quality) keeps the window answering and says in
    // its title how far it has got; the title comes back once frames are quick again.
    bool titled = false;
    const ProgressCallback progress = [&](const RenderProgress& p) {
        glfwPollEvents();
        if (p.elapsedMs > 500.0 && p.samplesDone < p.samplesTotal) {
            const std::string title = std::string(kProgram) + ": sample " + std::to_string(p.samplesDone) + " of " +
                                      std::to_string(p.samplesTotal);
            glfwSetWindowTitle(m_window, title.c_str());
            titled = true;
        }
        return true;
    };
    auto ticket = m_renderer->submit(*m_prepared, s, target, inFlight == 1 ? progress : ProgressCallback{});
    if (titled) glfwSetWindowTitle(m_window, kProgram);
    const double submitMs = msSince(t0);
    const bool rendered = ticket.ok();
    if (rendered) {
        m_overlapped += !m_pending.empty();
        m_pending.push_back({*ticket, submitMs, s.focusAt.has_value(), s.spp});
    } else {
        if (m_lastError != ticket.error().message) report(ticket.error().message, true);
        m_lastError = ticket.error().message;
        m_settings.focusAt.reset();
        screenshot = false;
        m_renderMs.push_back(submitMs);
        m_allRenderMs.push_back(submitMs);
    }
    // With two in flight the frame before is taken now (the device has done it first, or does it
    // while this waits); with one, this frame; after a frame that failed, the one before it.
    bool done = true;
    while (m_pending.size() > (rendered ? inFlight - 1 : 0))
        done = retire();
    if (!done) screenshot = false; // this frame's wait failed (reported)

    // The overlay.
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    OverlayActions act;
    if (m_showOverlay) {
        m_overlay.settings = &m_settings;
        m_overlay.camera = &m_camera;
        m_overlay.last = m_last ? &*m_last : nullptr;
        m_overlay.lastError = m_lastError;
        m_overlay.width = extent.width, m_overlay.height = extent.height;
        m_overlay.device = m_device->name();
        m_overlay.sceneName = m_sceneName;
        m_overlay.swapchainFormat = formatName(m_swapchain.format());
        m_overlay.presentMode = presentModeName(m_swapchain.presentMode());
        m_overlay.vsync = m_o.vsync;
        m_overlay.messages = &m_messages;
        double f = 0, r = 0;
        for (double v : m_frameMs)
            f += v;
        for (double v : m_renderMs)
            r += v;
        m_overlay.frameMs = m_frameMs.empty() ? 0.0 : f / double(m_frameMs.size());
        m_overlay.renderMs = r / double(m_renderMs.size());
        act = drawOverlay(m_overlay);
    }
    ImGui::Render();
    while (m_renderMs.size() > 30)
        m_renderMs.pop_front();

    VkCommandBuffer cmd = fo.cmd;
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VIEWER_VK(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
    VkImage image = m_swapchain.image(index);
    VkClearValue black{};
    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = rendered ? m_swapchain.loadPass() : m_swapchain.clearPass();
    rp.framebuffer = m_swapchain.framebuffer(index);
    rp.renderArea = {{0, 0}, extent};
    rp.clearValueCount = 1;
    rp.pClearValues = &black;
    vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
    if (screenshot) { // what is shown: Penumbra's image and the panel over it
        PENUMBRA_TRY(m_readback.ensure(*m_device, VkDeviceSize(extent.width) * extent.height * 4));
        VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
        b.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        b.oldLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = image;
        b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                             nullptr, 0, nullptr, 1, &b);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {extent.width, extent.height, 1};
        vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, m_readback.buffer, 1, &region);
        b.srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        b.dstAccessMask = 0; // presentation needs no access mask: the semaphore orders it
        b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        b.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        VkMemoryBarrier host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                             VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &host, 0, nullptr,
                             1, &b);
    }
    VIEWER_VK(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

    // After Penumbra's signal, or straight after the acquire when it could not render.
    const VkSemaphore waitFor = rendered ? fo.rendered : fo.acquired;
    const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    const VkSemaphore presentReady = m_swapchain.presentReady(index);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &waitFor;
    si.pWaitDstStageMask = &waitStage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &presentReady;
    VIEWER_VK(vkQueueSubmit(m_device->queue(), 1, &si, fo.fence), "vkQueueSubmit (overlay)");
    fo.submitted = true;
    VkSwapchainKHR sc = m_swapchain.handle();
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &presentReady;
    pi.swapchainCount = 1;
    pi.pSwapchains = &sc;
    pi.pImageIndices = &index;
    const VkResult presented = vkQueuePresentKHR(m_device->queue(), &pi);
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR)
        m_recreate = true;
    else
        VIEWER_VK(presented, "vkQueuePresentKHR");
    if (inFlight == 1) PENUMBRA_TRY(waitForSlot(fo)); // else the slot's next frame waits for it
    m_slot = (m_slot + 1) % uint32_t(m_frames.size());

    if (screenshot) PENUMBRA_TRY(writeScreenshot(screenshotPath, *m_last));

    // What the panel asked for, for the next frame.
    if (act.frameScene) m_camera.reset(framingCamera(m_scene, m_camera.camera().yFov), m_radius);
    if (act.screenshot) m_screenshotRequested = true;
    if (act.vsyncChanged) m_o.vsync = m_overlay.vsync, m_recreate = true;
    if (act.environmentChanged)
        if (auto r = applyEnvironmentSliders(); !r) report(r.error().message, true);
    const bool wantSrgb = m_settings.encoding == OutputEncoding::SrgbFramebuffer;
    const VkFormat f = m_swapchain.format();
    if (wantSrgb != (f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_R8G8B8A8_SRGB)) m_recreate = true;
    return {};
}

// The PNG of what was shown (with the panel, unless it is hidden) and the EXR of the linear
// accumulation beside it.
Result<void> App::writeScreenshot(const std::string& path, const RenderOutput& out) {
    const VkExtent2D e = m_swapchain.extent();
    Image8 img(e.width, e.height);
    std::memcpy(img.pixels.data(), m_readback.mapped, img.pixels.size());
    const VkFormat f = m_swapchain.format();
    if (f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_B8G8R8A8_UNORM)
        for (size_t i = 0; i < img.pixels.size(); i += 4)
            std::swap(img.pixels[i], img.pixels[i + 2]);
    for (size_t i = 3; i < img.pixels.size(); i += 4)
        img.pixels[i] = 255;
    PENUMBRA_TRY(writePng(path, img));
    std::filesystem::path exr = path;
    exr.replace_extension(".exr");
    PENUMBRA_TRY(writeExr(exr, out.mean));
    report("wrote " + path + " and " + exr.string() + " (" + std::to_string(out.spp) + " spp)", false);
    return {};
}

Result<void> App::run() {
    auto last = std::chrono::steady_clock::now();
    uint32_t frameIndex = 0;
    while (!glfwWindowShouldClose(m_window)) {
        if (m_o.frames && frameIndex >= m_o.frames) break;
        const auto t0 = std::chrono::steady_clock::now();
        glfwPollEvents();
        for (const ViewerOptions::At& r : m_o.resizes)
            if (r.frame == frameIndex) PENUMBRA_TRY(resizeWindow(r.what));
        for (const ViewerOptions::At& d : m_o.drops)
            if (d.frame == frameIndex) m_dropped.push_back(d.what);
        for (const ViewerOptions::At& e : m_o.environments)
            if (e.frame == frameIndex) { // as if the panel's sliders were moved
                if (std::sscanf(e.what.c_str(), "%f,%f", &m_overlay.envIntensity, &m_overlay.envRotation) != 2)
                    return badInput("--env-at: '" + e.what + "' is not INTENSITY,DEGREES");
                PENUMBRA_TRY(applyEnvironmentSliders());
            }
        handleDrops();
        int w = 0, h = 0;
        glfwGetFramebufferSize(m_window, &w, &h);
        if (w == 0 || h == 0) { // minimised: nothing to draw until it comes back
            glfwWaitEventsTimeout(0.1);
            continue;
        }
        const VkExtent2D e = m_swapchain.extent();
        if (m_recreate || uint32_t(w) != e.width || uint32_t(h) != e.height) PENUMBRA_TRY(recreateSwapchain());
        const double seconds = std::chrono::duration<double>(t0 - last).count();
        last = t0;
        handleInput(seconds);

        // The slot's semaphores and command buffer are free once its last overlay (two frames
        // back) has finished.
        PENUMBRA_TRY(waitForSlot(m_frames[m_slot]));
        uint32_t index = 0;
        const VkResult acquired = vkAcquireNextImageKHR(m_device->device(), m_swapchain.handle(), UINT64_MAX,
                                                        m_frames[m_slot].acquired, VK_NULL_HANDLE, &index);
        if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
            m_recreate = true;
            continue;
        }
        if (acquired < 0) return renderFailure(std::string("vkAcquireNextImageKHR failed: ") + vkResultName(acquired));
        const bool finalFrame = m_o.frames && frameIndex + 1 == m_o.frames;
        const bool automatic = finalFrame && !m_o.screenshot.empty();
        const bool screenshot = (automatic || m_screenshotRequested) && m_swapchain.canCopyFrom();
        std::string path = m_o.screenshot;
        if (!automatic) {
            char name[64];
            std::snprintf(name, sizeof(name), "penumbra-screenshot-%03u.png", m_screenshots);
            path = name;
        }
        if (m_screenshotRequested && !m_swapchain.canCopyFrom())
            report("screenshots need a swapchain that can be copied from; this one cannot", true);
        if (screenshot && !automatic) ++m_screenshots;
        m_screenshotRequested = false;
        PENUMBRA_TRY(frame(index, screenshot, path));
        const double ms = msSince(t0);
        m_frameMs.push_back(ms);
        m_allFrameMs.push_back(ms);
        while (m_frameMs.size() > 30)
            m_frameMs.pop_front();
        ++frameIndex;
    }
    PENUMBRA_TRY(drain()); // the last frame's output, for the figures below
    if (m_o.frames) {
        // Steady state: the first two frames build pipelines and scene data (kept when there is
        // nothing else).
        const size_t skip = m_allFrameMs.size() > 2 ? 2 : 0;
        std::vector<double> steady(m_allFrameMs.begin() + ptrdiff_t(skip), m_allFrameMs.end());
        std::sort(steady.begin(), steady.end());
        double mean = 0, render = 0;
        for (double v : steady)
            mean += v;
        for (size_t i = skip; i < m_allRenderMs.size(); ++i)
            render += m_allRenderMs[i] / double(m_allRenderMs.size() - skip);
        const VkExtent2D e = m_swapchain.extent();
        std::printf("%s: %u frames at %ux%u, %s on %s, at most %u in flight (%u submitted with the one before in "
                    "flight): frame %.1f ms mean, %.1f ms median, Penumbra's render call %.1f ms mean (frames "
                    "%zu..%u); %u spp accumulated; %u scene preparation(s)\n",
                    kProgram, frameIndex, e.width, e.height, std::string(toString(m_settings.quality)).c_str(),
                    m_device->name().c_str(), m_o.framesInFlight, m_overlapped,
                    steady.empty() ? 0.0 : mean / double(steady.size()),
                    steady.empty() ? 0.0 : steady[steady.size() / 2], render, skip + 1, frameIndex,
                    m_last ? m_last->spp : 0u, m_preparations);
    }
    return {};
}

bool parseAt(std::string_view text, ViewerOptions::At& at) {
    const size_t colon = text.find(':');
    if (colon == std::string_view::npos || colon + 1 >= text.size()) return false;
    if (std::from_chars(text.data(), text.data() + colon, at.frame).ec != std::errc()) return false;
    at.what = std::string(text.substr(colon + 1));
    return true;
}

} // namespace

Result<ViewerOptions> parseViewerOptions(int argc, const char* const* argv) {
    ViewerOptions o;
    std::vector<const char*> rest{argv[0]};
    bool sizeGiven = false;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        auto value = [&](const char* flag) -> Result<std::string_view> {
            if (i + 1 >= argc) return badInput(std::string(flag) + " needs a value");
            return std::string_view(argv[++i]);
        };
        if (a == "--frames") {
            auto v = value("--frames");
            PENUMBRA_TRY(v);
            if (std::from_chars(v->data(), v->data() + v->size(), o.frames).ec != std::errc() || o.frames == 0 ||
                o.frames > 1000000)
                return badInput("--frames: '" + std::string(*v) + "' is not a count in 1..1000000");
        } else if (a == "--screenshot") {
            auto v = value("--screenshot");
            PENUMBRA_TRY(v);
            o.screenshot = std::string(*v);
            static const char* const kPng[] = {".png", nullptr};
            PENUMBRA_TRY(checkOutputPath(o.screenshot, kPng));
        } else if (a == "--frames-in-flight") {
            auto v = value("--frames-in-flight");
            PENUMBRA_TRY(v);
            if (*v != "1" && *v != "2") return badInput("--frames-in-flight: '" + std::string(*v) + "' is not 1 or 2");
            o.framesInFlight = *v == "1" ? 1 : 2;
        } else if (a == "--vsync") {
            auto v = value("--vsync");
            PENUMBRA_TRY(v);
            if (*v != "on" && *v != "off") return badInput("--vsync: '" + std::string(*v) + "' is not on or off");
            o.vsync = *v == "on";
        } else if (a == "--fly") {
            o.fly = true;
        } else if (a == "--no-overlay") {
            o.overlay = false;
        } else if (a == "--resize-at" || a == "--drop-at" || a == "--env-at") {
            const std::string flag(a);
            auto v = value(flag.c_str());
            PENUMBRA_TRY(v);
            ViewerOptions::At at;
            if (!parseAt(*v, at)) return badInput(flag + ": '" + std::string(*v) + "' is not N:VALUE");
            (a == "--drop-at" ? o.drops : a == "--env-at" ? o.environments : o.resizes).push_back(at);
        } else {
            sizeGiven = sizeGiven || a == "--width" || a == "--height";
            rest.push_back(argv[i]);
        }
    }
    if (!o.screenshot.empty() && !o.frames)
        return badInput("--screenshot needs --frames N (the frame it is taken after)");
    auto render = cli::parse(int(rest.size()), rest.data());
    PENUMBRA_TRY(render);
    o.render = std::move(*render);
    if (!sizeGiven) o.render.settings.width = 1280, o.render.settings.height = 720;
    return o;
}

const char* viewerUsage() {
    return R"(penumbra-viewer: explore a scene interactively with Penumbra.

usage: penumbra-viewer [viewer options] [penumbra-render options]

Every penumbra-render option sets the viewer's start (--scene, --env, --quality, --spp per
frame, --width/--height of the window, default 1280x720, ...; --out is not used).

  --vsync on|off         present with vsync (fifo, the default) or without (immediate/mailbox)
  --frames-in-flight 1|2 raster frames Penumbra has on the device at once (default 2: the next
                         frame is recorded while the device renders this one); 1 waits for each
  --fly                  start in fly mode (F toggles orbit and fly)
  --no-overlay           hide the panel (Tab toggles it)
  --frames N             render N frames, then exit, printing the frame times
  --screenshot FILE.png  after the last of --frames: FILE.png (what was shown: with the panel
                         unless --no-overlay) and FILE.exr (the linear accumulation)
  --resize-at N:WxH      automation: resize the window before frame N
  --drop-at N:FILE       automation: FILE is dropped on the window before frame N
  --env-at N:I,DEG       automation: the panel's environment intensity and rotation set to I
                         and DEG before frame N

Mouse and keys: orbit with the left button, pan with the middle, zoom with the wheel; in fly
mode WASD, E/Q and the right button look; Ctrl+click focuses the lens on the surface under
the cursor; Home frames the scene; F12 saves penumbra-screenshot-NNN.png/.exr; Esc quits.
Drop a .gltf, .glb, .exr or .hdr file on the window to load it (a bad file is reported and the
scene stays).
)";
}

int runViewer(const ViewerOptions& options) {
    auto fail = [&](const Error& e) {
        std::fprintf(stderr, "%s: %s\n", kProgram, e.message.c_str());
        return e.kind == ErrorKind::BadInput ? 2 : 1;
    };
    {
        App app(options); // destroyed before the count below: its teardown is validated too
        if (auto r = app.start(); !r) return fail(r.error());
        if (auto r = app.run(); !r) return fail(r.error());
    }
    if (size_t n = validationMessageCount())
        return fail(renderFailure(std::to_string(n) + " validation message(s) (printed above)"));
    return 0;
}

} // namespace penumbra::viewer
