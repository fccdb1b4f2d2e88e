// Embedding Penumbra in a host that owns the Vulkan device (README "Embedding Penumbra").
// The only public header that speaks Vulkan: the handles here are the host's own, lent to
// Penumbra; the one of Penumbra's that comes back is its timeline semaphore, for the host's
// submissions to wait on (frameCompletion).
//
//   // 1. Create the device with what Penumbra needs (besides the host's own wishes):
//   penumbra::HostFeatures need = penumbra::hostRequirements();
//   //    need.extensions into VkDeviceCreateInfo; need.enable(f12, f13) on the feature chain.
//   // 2. Lend it:
//   penumbra::HostDevice host{instance, physical, device, family, queue, VK_API_VERSION_1_3};
//   host.extensions = {need.extensions.begin(), need.extensions.end()};
//   host.features.enabledIn(f12, f13); // what the device was created with
//   auto renderer = penumbra::Renderer::createOnHostDevice(host); // error value: what is missing
//   // 3. Render into the host's image, ordered by the host's semaphores:
//   penumbra::HostImage target{image, view, VK_FORMAT_B8G8R8A8_SRGB, width, height};
//   target.wait = {{acquired, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT}};
//   target.signal = {{rendered, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT}};
//   auto out = renderer->render(prepared, settings, target);
//   // or, with the next frame recorded while the device runs this one (Renderer::submit):
//   auto ticket = renderer->submit(prepared, settings, target);
//   penumbra::HostSemaphore done = penumbra::frameCompletion(*renderer, *ticket); // wait on it, or on `rendered`
//   ...
//   auto out = renderer->wait(*ticket); // once the host needs the RenderOutput (or the slot)
//
// Rules of the road:
// - Penumbra submits on the lent queue from the thread that calls it: the host must not use
//   that queue from another thread during a Renderer call (Vulkan's external synchronisation).
// - Everything Penumbra made is destroyed with the Renderer (and its PreparedScenes), before
//   the host destroys its device; the host's objects are never destroyed by Penumbra.
// - A render call returns when its GPU work has finished: by then the signal semaphores are
//   signalled and the image is in its final layout. A submit returns once the work is
//   submitted: the semaphores are signalled when the device gets there, and the image, its view
//   and the semaphores must live until then (Renderer::ready, wait, or the host's own wait on a
//   signal semaphore or on frameCompletion say when). Validation messages of a lent device go
//   to the host's own messenger (Renderer::validationEnabled() is false).
// - A render that returns an error has waited for and signalled none of the semaphores when
//   the error is about its input (BadInput: settings, target, camera), which is checked before
//   any work; a binary wait semaphore is then still signalled, and the host consumes it (the
//   viewer submits its own pass waiting on it). A RenderFailure (device lost, out of memory)
//   leaves them undefined, as the device is.
// - Destroying the Renderer waits for Penumbra's own submissions only (its timeline), not
//   for the host's device to be idle.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace penumbra {

class Renderer; // penumbra/renderer.h
struct FrameTicket;

// The device features Penumbra uses (all core in Vulkan 1.2 and 1.3).
struct HostFeatureSet {
    bool dynamicRendering = false, synchronization2 = false, maintenance4 = false; // 1.3
    bool timelineSemaphore = false, scalarBlockLayout = false;                     // 1.2

    // Turns on, in the host's feature chain, those set here (the rest are left as they are).
    void enable(VkPhysicalDeviceVulkan12Features& f12, VkPhysicalDeviceVulkan13Features& f13) const;
    // Sets those the chain turns on: what the host created its device with.
    void enabledIn(const VkPhysicalDeviceVulkan12Features& f12, const VkPhysicalDeviceVulkan13Features& f13);
};

// What a host device must have: Vulkan 1.3, a queue family with graphics and compute, and
// these extensions and features enabled at vkCreateDevice.
struct HostRequirements {
    uint32_t apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> extensions;
    HostFeatureSet features;
};
HostRequirements hostRequirements();

// The host's device, lent to a Renderer for its lifetime.
struct HostDevice {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queueFamily = 0; // needs graphics and compute
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t apiVersion = 0; // VkApplicationInfo::apiVersion the instance was created with
    // What vkCreateDevice enabled: Penumbra checks these against hostRequirements() and says
    // what is missing (Vulkan cannot be asked afterwards).
    std::vector<std::string> extensions;
    HostFeatureSet features;
};

// A semaphore the render waits for or signals: binary (value 0) or timeline (the value).
struct HostSemaphore {
    VkSemaphore semaphore = VK_NULL_HANDLE;
    uint64_t value = 0;
    // Wait: the stages that wait (Penumbra first touches the image at colour attachment
    // output). Signal: the stages that signal (Penumbra adds HostImage::nextStages, so the
    // transition into newLayout is always before the signal).
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
};

// The host's image that a render writes its display-encoded result to, in place of the CPU
// copy (RenderOutput::display stays empty). It needs VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, one
// 2D level and layer, the settings' width and height, and one of R8G8B8A8 or B8G8R8A8 in
// _SRGB (for OutputEncoding::SrgbFramebuffer) or _UNORM (the other encodings; data views on
// either) form: the encoding follows from the format, as on Penumbra's own targets.
struct HostImage {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE; // a colour view of the whole image in `format`
    VkFormat format = VK_FORMAT_UNDEFINED;
    uint32_t width = 0, height = 0;
    // The layout the image is in when the render's work starts (UNDEFINED: its contents may
    // be discarded; every pixel is written) and the one it is left in. Penumbra makes both
    // transitions itself, on the lent queue family (no ownership transfer).
    VkImageLayout oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImageLayout newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    // Stages and accesses of the host's work that reads the image after the signal (for the
    // image barrier into newLayout; the semaphore orders the rest).
    VkPipelineStageFlags2 nextStages = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkAccessFlags2 nextAccess = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
    std::vector<HostSemaphore> wait;   // waited for before the image is written
    std::vector<HostSemaphore> signal; // signalled once it is written and transitioned
};

// A submitted frame's completion as a semaphore the host's own submissions may wait on:
// Penumbra's timeline semaphore at FrameTicket::timeline, with ALL_COMMANDS as the waiting
// stages (narrow them as the host's work allows). The device signals it when it has finished
// every command of the frame, the transition into HostImage::newLayout included. The host only
// waits on it (never signals or destroys it), and not after the Renderer is destroyed. A ticket
// of another Renderer, or none, gives a null semaphore.
HostSemaphore frameCompletion(const Renderer& renderer, const FrameTicket& frame);

} // namespace penumbra
