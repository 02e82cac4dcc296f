#include "engine/viewer.h"

#include "engine/scene/scene_setup.h"

#define GLFW_INCLUDE_VULKAN
#include "common/json_doc.h"
#include "engine/vk/gpu_resources.h"
#include "engine/vk/vk_check.h"
#include "texelgen/baker.h"

#include <GLFW/glfw3.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <glm/geometric.hpp>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>
#include <memory>
#include <optional>

namespace vkh {
namespace {

constexpr float kMovingMeshLodPixels = 1.0f;
constexpr double kStillSeconds = 0.1;

struct Swapchain {
    VkSwapchainKHR handle = VK_NULL_HANDLE;
    VkExtent2D extent{};
    VkFormat format = VK_FORMAT_UNDEFINED;
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkFramebuffer> framebuffers;
};

// The panel draws in a render pass over the blitted frame.
VkRenderPass makeUiPass(VkDevice dev, VkFormat format) {
    VkAttachmentDescription a{};
    a.format = format;
    a.samples = VK_SAMPLE_COUNT_1_BIT;
    a.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    a.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    a.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.dstSubpass = 0;
    dep.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dep.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    ci.attachmentCount = 1;
    ci.pAttachments = &a;
    ci.subpassCount = 1;
    ci.pSubpasses = &sub;
    ci.dependencyCount = 1;
    ci.pDependencies = &dep;
    VkRenderPass rp = VK_NULL_HANDLE;
    VK_CHECK(vkCreateRenderPass(dev, &ci, nullptr, &rp));
    return rp;
}

void destroyTargets(VkDevice dev, Swapchain& sc) {
    for (VkFramebuffer f : sc.framebuffers)
        vkDestroyFramebuffer(dev, f, nullptr);
    for (VkImageView v : sc.views)
        vkDestroyImageView(dev, v, nullptr);
    sc.framebuffers.clear();
    sc.views.clear();
}

void makeTargets(VkDevice dev, Swapchain& sc, VkRenderPass pass) {
    for (VkImage im : sc.images) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = im;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = sc.format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView v = VK_NULL_HANDLE;
        VK_CHECK(vkCreateImageView(dev, &vi, nullptr, &v));
        sc.views.push_back(v);
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = pass;
        fi.attachmentCount = 1;
        fi.pAttachments = &v;
        fi.width = sc.extent.width;
        fi.height = sc.extent.height;
        fi.layers = 1;
        VkFramebuffer fb = VK_NULL_HANDLE;
        VK_CHECK(vkCreateFramebuffer(dev, &fi, nullptr, &fb));
        sc.framebuffers.push_back(fb);
    }
}

Swapchain makeSwapchain(Device& dev, VkSurfaceKHR surface, GLFWwindow* window, VkSwapchainKHR old) {
    VkSurfaceCapabilitiesKHR caps;
    VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(dev.physical(), surface, &caps));
    uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(dev.physical(), surface, &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkGetPhysicalDeviceSurfaceFormatsKHR(dev.physical(), surface, &n, formats.data());
    VkSurfaceFormatKHR fmt = formats[0];
    for (const auto& f : formats)
        if (f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB)
            fmt = f; // blits into sRGB encode, matching the PNG output
    Swapchain sc;
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    sc.extent = caps.currentExtent.width != UINT32_MAX
                    ? caps.currentExtent
                    : VkExtent2D{uint32_t(std::max(w, 1)), uint32_t(std::max(h, 1))};
    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = surface;
    ci.minImageCount = std::max(2u, caps.minImageCount);
    if (caps.maxImageCount)
        ci.minImageCount = std::min(ci.minImageCount, caps.maxImageCount);
    ci.imageFormat = fmt.format;
    ci.imageColorSpace = fmt.colorSpace;
    ci.imageExtent = sc.extent;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    ci.presentMode = VK_PRESENT_MODE_FIFO_KHR;
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = old;
    VK_CHECK(vkCreateSwapchainKHR(dev.device(), &ci, nullptr, &sc.handle));
    sc.format = fmt.format;
    vkGetSwapchainImagesKHR(dev.device(), sc.handle, &n, nullptr);
    sc.images.resize(n);
    vkGetSwapchainImagesKHR(dev.device(), sc.handle, &n, sc.images.data());
    return sc;
}

struct Input {
    double lastX = 0, lastY = 0;
    bool orbiting = false, panning = false;
    double wheel = 0;
};

void onScroll(GLFWwindow* w, double, double dy) {
    static_cast<Input*>(glfwGetWindowUserPointer(w))->wheel += dy;
}

std::filesystem::file_time_type mtime(const std::string& f) {
    std::error_code ec;
    return f.empty() ? std::filesystem::file_time_type{} : std::filesystem::last_write_time(f, ec);
}

} // namespace

int runViewer(const ViewerConfig& cfg) {
    if (!glfwInit()) {
        std::fprintf(stderr, "vkhair view: no display (cannot initialise GLFW; is DISPLAY set?)\n");
        return 1;
    }
    struct GlfwGuard {
        ~GlfwGuard() { glfwTerminate(); }
    } guard;
    if (!glfwVulkanSupported()) {
        std::fprintf(stderr, "vkhair view: no Vulkan surface support on this display\n");
        return 1;
    }
    auto content = cfg.load();
    if (!content) {
        std::fprintf(stderr, "vkhair: %s\n", content.error().message.c_str());
        return 1;
    }
    uint32_t nExt = 0;
    const char** ext = glfwGetRequiredInstanceExtensions(&nExt);
    DeviceOptions o;
    o.validation = cfg.validate;
    o.select = cfg.device;
    o.swapchain = true;
    for (uint32_t i = 0; i < nExt; ++i)
        o.instanceExtensions.push_back(ext[i]);
    auto dev = Device::create(o);
    if (!dev) {
        std::fprintf(stderr, "vkhair: %s\n", dev.error().message.c_str());
        return 1;
    }
    Device& d = **dev;
    auto renderer = HairRenderer::create(d);
    if (!renderer) {
        std::fprintf(stderr, "vkhair: %s\n", renderer.error().message.c_str());
        return 1;
    }
    (*renderer)->setScene(*content);
    RenderSettings settings = content->settings;
    if (!settings.materials.empty())
        settings.shading = settings.materials[0]; // the panel starts from the scene's hair
    const Camera home = settings.camera;

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(int(settings.width), int(settings.height), "vkhair view",
                                          nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "vkhair view: cannot open a window on this display\n");
        return 1;
    }
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    if (glfwCreateWindowSurface(d.instance(), window, nullptr, &surface) != VK_SUCCESS) {
        std::fprintf(stderr, "vkhair view: cannot create a Vulkan surface for the window\n");
        glfwDestroyWindow(window);
        return 1;
    }
    VkBool32 canPresent = VK_FALSE;
    vkGetPhysicalDeviceSurfaceSupportKHR(d.physical(), d.queueFamily(), surface, &canPresent);
    if (!canPresent) {
        std::fprintf(stderr, "vkhair view: %s cannot present to this window\n", d.name().c_str());
        vkDestroySurfaceKHR(d.instance(), surface, nullptr);
        glfwDestroyWindow(window);
        return 1;
    }
    Swapchain sc = makeSwapchain(d, surface, window, VK_NULL_HANDLE);
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore acquired = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSemaphore(d.device(), &sci, nullptr, &acquired));
    Input input;
    glfwSetWindowUserPointer(window, &input);
    glfwSetScrollCallback(window, onScroll); // before ImGui, which chains to it

    // The panel: Dear ImGui over the blitted frame.
    VkRenderPass uiPass = makeUiPass(d.device(), sc.format);
    makeTargets(d.device(), sc, uiPass);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui_ImplGlfw_InitForVulkan(window, true);
    VkDescriptorPool uiPool = VK_NULL_HANDLE;
    {
        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};
        VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        pci.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
        pci.maxSets = 16;
        pci.poolSizeCount = 1;
        pci.pPoolSizes = &size;
        VK_CHECK(vkCreateDescriptorPool(d.device(), &pci, nullptr, &uiPool));
    }
    ImGui_ImplVulkan_InitInfo ii{};
    ii.Instance = d.instance();
    ii.PhysicalDevice = d.physical();
    ii.Device = d.device();
    ii.QueueFamily = d.queueFamily();
    ii.Queue = d.queue();
    ii.DescriptorPool = uiPool;
    ii.MinImageCount = 2;
    ii.ImageCount = uint32_t(sc.images.size());
    ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ii.CheckVkResultFn = [](VkResult r) { VK_CHECK(r); };
    ImGui_ImplVulkan_Init(&ii, uiPass);
    {
        VkCommandBuffer fc = d.beginCommands();
        ImGui_ImplVulkan_CreateFontsTexture(fc);
        d.submitAndWait(fc);
        ImGui_ImplVulkan_DestroyFontUploadObjects();
    }

    // What the panel edits beyond `settings`: cluster shape and the texture's recipe.
    std::vector<SceneCluster> baseClusters = content->clusters;
    std::vector<uint32_t> clusterMaterials = content->clusterMaterials;
    std::vector<uint32_t> clusterTextures = content->clusterTextures;
    // The scene's textures as uploaded; a re-bake replaces the first.
    std::vector<texelgen::FuzzyTexture> textures = content->textures;
    float radiusScale = 1.0f,
          clusterTension = baseClusters.empty() ? 0.0f : float(baseClusters[0].shape.tension);
    // A texture's recipe, from its provenance, for the panel to edit.
    auto recipeOf = [](const texelgen::FuzzyTexture& t) {
        std::optional<texelgen::BakeRecipe> r;
        if (auto prov = JsonDoc::parse(t.provenance, "provenance"))
            if (prov->root().isObject() && prov->root().isMember("recipe"))
                if (auto parsed =
                        texelgen::parseRecipeValue(*prov, prov->root()["recipe"], "recipe"))
                    r = *parsed;
        return r;
    };
    std::vector<std::string> textureNames = content->textureNames;
    // Light through hair is rebuilt (on the CPU) when the lights change, once
    // the panel lets go of the slider.
    std::vector<Light> shadowLights = content->settings.lights;
    bool haveShadows = !content->shadows.empty();
    std::vector<MeshPrimitive> shadowMeshes = content->meshes;
    std::string meshKey = content->meshKey;
    auto rebuildShadows = [&] {
        ShadowOptions opts;
        opts.resolution = settings.shadowResolution;
        ShadowVolume v = shadowVolumeFor(baseClusters, clusterTextures, clusterMaterials, textures,
                                         settings.materials, shadowMeshes, meshKey, settings.lights,
                                         opts);
        (*renderer)->setShadowVolume(&v, settings.lights);
        shadowLights = settings.lights;
        haveShadows = true;
    };
    int editTexture = 0, bakingTexture = 0; // which texture the panel edits, and re-bakes
    std::optional<texelgen::BakeRecipe> recipe = recipeOf(textures[0]);
    std::future<texelgen::FuzzyTexture> bakeJob;
    auto bakeStart = std::chrono::steady_clock::now();
    // Shared with the bake thread, which outlives nothing: the job is waited for on exit.
    auto bakeFraction = std::make_shared<std::atomic<float>>(0.0f);
    // Frames are rendered only when something changed (settings, or what the
    // renderer holds); otherwise the last image is presented again.
    bool sceneDirty = true, idle = false;
    std::optional<RenderSettings> lastRendered;
    auto rebuildClusters = [&] {
        if (baseClusters.empty())
            return;
        std::vector<SceneCluster> edited = baseClusters;
        for (auto& c : edited) {
            c.shape.rootRadius *= radiusScale;
            c.shape.tipRadius *= radiusScale;
            for (auto& k : c.shape.radiusProfile)
                k.y *= radiusScale;
            c.shape.tension = clusterTension;
        }
        (*renderer)->setClusters(
            buildClusterRings(edited, clusterMaterials, clusterTextures, textureWidths(textures)));
        sceneDirty = true;
    };
    auto watched = mtime(cfg.watchFile);
    if (!cfg.watchFile.empty())
        std::fprintf(stderr, "vkhair view: watching %s (it reloads when it changes)\n",
                     cfg.watchFile.c_str());
    int frame = 0, exitCode = 0, movingFrames = 0, stillFrames = 0;
    double movingSecs = 0.0, stillSecs = 0.0;
    // From the last frame that moved the camera to the first full-resolution
    // frame presented after it (the largest seen, and the count of stops).
    double refineSecs = 0.0;
    int stops = 0;
    bool refinePending = false;
    // Exact statistics walk whole lists and count fragments with atomics;
    // the overlay shows the free approximations unless asked.
    bool exactStats = false;
    auto t0 = std::chrono::steady_clock::now();
    double fps = 0.0;           // loop iterations a second, rendered or not
    double lastFrameSecs = 0.0; // the last rendered frame, render to present
    bool wantShot = false, prevS = false, prevR = false, prevF = false;
    glm::vec3 lastEye = settings.camera.eye, lastTarget = settings.camera.target;
    auto lastMove = std::chrono::steady_clock::now() - std::chrono::seconds(1);
    // The image `vkhair render` writes for this view: full mesh, full size.
    auto screenshot = [&](const std::string& path) {
        RenderSettings shot = settings;
        shot.meshLodPixels = 0.0f;
        RgbaImage img = (*renderer)->render(shot, VolumePlacement::standing(), nullptr, true);
        if (auto w = writeImage(path, img); !w) {
            std::fprintf(stderr, "vkhair: %s\n", w.error().message.c_str());
            return false;
        }
        std::fprintf(stderr, "vkhair view: wrote %s\n", path.c_str());
        return true;
    };
    FrameStats st;
    bool recreate = false;
    while (!glfwWindowShouldClose(window)) {
        // Idle (nothing changed last frame) and not baking: sleep until an
        // event, or a tenth of a second for the file watch — 5 ms in scripted
        // runs, so that N frames also span some time.
        if (idle && !bakeJob.valid())
            glfwWaitEventsTimeout(cfg.frames > 0 ? 0.005 : 0.1);
        else
            glfwPollEvents();
        ImGui_ImplVulkan_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.8f);
        ImGui::Begin("vkhair", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
        // The view renders on change, so the rate that matters is that of a
        // rendered frame, not of the loop.
        ImGui::Text("%.1f fps (last frame %.0f ms), GPU %.1f ms",
                    lastFrameSecs > 0.0 ? 1.0 / lastFrameSecs : 0.0, lastFrameSecs * 1e3, st.gpuMs);
        ImGui::Text("mesh %.1f  slice %.2f  count %.1f  append %.1f  resolve %.1f ms", st.meshMs,
                    st.sliceMs, st.countMs, st.appendMs, st.resolveMs);
        if (exactStats)
            ImGui::Text("%llu fragments, %llu nodes, longest list %u, %u bucket(s)",
                        (unsigned long long)st.fragments, (unsigned long long)st.nodes,
                        st.longestList, st.buckets);
        else
            ImGui::Text("~%llu fragments, %llu nodes, longest walked %u, %u bucket(s)",
                        (unsigned long long)st.fragmentInvocations, (unsigned long long)st.nodes,
                        st.longestList, st.buckets);
        ImGui::Checkbox("exact statistics (slower)", &exactStats);
        if (ImGui::CollapsingHeader("Light", ImGuiTreeNodeFlags_DefaultOpen) &&
            !settings.lights.empty()) {
            ImGui::SliderFloat3("direction", &settings.lights[0].vector.x, -1.0f, 1.0f);
            ImGui::ColorEdit3("colour", &settings.lights[0].color.x);
            ImGui::Checkbox("shadows (light through hair)", &settings.shadows);
        }
        if (ImGui::CollapsingHeader("Hair shading", ImGuiTreeNodeFlags_DefaultOpen)) {
            Shading& sh = settings.shading;
            bool changed = ImGui::ColorEdit3("hair colour", &sh.hairColor.x);
            changed |= ImGui::SliderFloat("ambient", &sh.ambient, 0.0f, 1.0f);
            changed |= ImGui::SliderFloat("Kd", &sh.kd, 0.0f, 2.0f);
            changed |= ImGui::SliderFloat("Ks", &sh.ks, 0.0f, 2.0f);
            changed |= ImGui::SliderFloat("exponent p", &sh.exponent, 1.0f, 200.0f);
            changed |= ImGui::SliderFloat("density scale", &sh.densityScale, 0.05f, 8.0f);
            int model = int(sh.model);
            if (ImGui::Combo("model", &model, "Kajiya-Kay\0lobes (R, TRT, TT)\0")) {
                sh.model = Shading::Model(model);
                changed = true;
            }
            if (sh.model == Shading::Model::kLobes) {
                changed |= ImGui::SliderFloat("lobe shift (deg)", &sh.lobeShiftDegrees, -20.0f, 20.0f);
                changed |= ImGui::SliderFloat("lobe width (deg)", &sh.lobeWidthDegrees, 1.0f, 30.0f);
                changed |= ImGui::SliderFloat("transmission", &sh.transmission, 0.0f, 3.0f);
            }
            if (changed)
                for (auto& m : settings.materials)
                    m = sh; // the panel edits all hair at once
        }
        if (ImGui::CollapsingHeader("Slicing")) {
            ImGui::SliderFloat("cluster slice angle", &settings.clusterSliceDegrees, 1.0f, 15.0f,
                               "%.1f deg");
            ImGui::SliderFloat("box slice spacing", &settings.sliceSpacing, 0.25f, 4.0f,
                               "%.2f cells");
        }
        if (!baseClusters.empty() && ImGui::CollapsingHeader("Clusters")) {
            bool changed = ImGui::SliderFloat("radius scale", &radiusScale, 0.3f, 3.0f);
            changed |= ImGui::SliderFloat("tension", &clusterTension, -1.0f, 1.0f);
            if (changed)
                rebuildClusters();
        }
        const bool textureOpen =
            (recipe || textures.size() > 1) && ImGui::CollapsingHeader("Fuzzy texture");
        if (textureOpen && textures.size() > 1) {
            auto name = [&](int i) {
                return size_t(i) < textureNames.size() ? textureNames[size_t(i)]
                                                       : "texture " + std::to_string(i);
            };
            if (ImGui::BeginCombo("texture", name(editTexture).c_str())) {
                for (int i = 0; i < int(textures.size()); ++i)
                    if (ImGui::Selectable(name(i).c_str(), i == editTexture) && i != editTexture) {
                        editTexture = i;
                        recipe = recipeOf(textures[size_t(i)]);
                    }
                ImGui::EndCombo();
            }
            if (!recipe)
                ImGui::TextUnformatted("(read from a file without a recipe: nothing to edit)");
        }
        if (textureOpen && recipe) {
            texelgen::SeedStrand& seed = recipe->seeds[0];
            float amp = float(seed.amplitude), freq = float(seed.frequency),
                  ten = float(seed.tension);
            int clusters = int(recipe->clusters), res = int(recipe->resolution[0]);
            bool edit = false;
            if (!seed.preset.empty()) {
                edit |= ImGui::SliderFloat("curl amplitude", &amp, 0.0f, 0.3f);
                edit |= ImGui::SliderFloat("curl frequency", &freq, 0.0f, 8.0f);
            }
            edit |= ImGui::SliderFloat("strand tension", &ten, -1.0f, 1.0f);
            edit |= ImGui::SliderInt("clusters", &clusters, 0, 32);
            edit |= ImGui::SliderInt("resolution", &res, 16, 128);
            if (edit) {
                seed.amplitude = amp, seed.frequency = freq, seed.tension = ten;
                if (!seed.preset.empty())
                    (void)texelgen::resolvePreset(seed);
                recipe->clusters = uint32_t(clusters);
                recipe->resolution = {uint32_t(res), uint32_t(res), uint32_t(res)};
            }
            bool baking = bakeJob.valid();
            if (baking) {
                double secs =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - bakeStart)
                        .count();
                float done = bakeFraction->load();
                ImGui::ProgressBar(done, ImVec2(-1.0f, 0.0f));
                ImGui::Text("baking in the background: %.0f%%, %.1f s", 100.0 * done, secs);
            } else if (ImGui::Button("Re-bake")) {
                bakeStart = std::chrono::steady_clock::now();
                bakeFraction->store(0.0f);
                bakingTexture = editTexture;
                bakeJob = std::async(std::launch::async, [r = *recipe, f = bakeFraction] {
                    texelgen::BakeOptions bo;
                    bo.threads = 1; // leave the other core to the renderer
                    bo.fraction = f.get();
                    return texelgen::bakeRecipe(r, bo).texture;
                });
            }
        }
        // A finished bake swaps in between frames.
        if (bakeJob.valid() &&
            bakeJob.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
            textures[size_t(bakingTexture)] = bakeJob.get();
            (*renderer)->setVolumes(texturePointers(textures));
            sceneDirty = true;
            rebuildClusters();
        }
        ImGui::End();
        ImGui::Render();
        const bool uiMouse = ImGui::GetIO().WantCaptureMouse;
        // Camera: orbit, pan, dolly about the target, keeping the up axis.
        double x, y;
        glfwGetCursorPos(window, &x, &y);
        bool left = !uiMouse && glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
        bool right =
            !uiMouse && (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
                         glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS);
        if (uiMouse)
            input.wheel = 0.0;
        Camera& c = settings.camera;
        glm::vec3 off = c.eye - c.target;
        float dist = glm::length(off);
        if (left && input.orbiting) {
            float az = std::atan2(off.x, off.z) - float(x - input.lastX) * 0.01f;
            float el =
                std::asin(glm::clamp(off.y / dist, -1.0f, 1.0f)) + float(y - input.lastY) * 0.01f;
            el = glm::clamp(el, -1.5f, 1.5f);
            c.eye = c.target + dist * glm::vec3(std::cos(el) * std::sin(az), std::sin(el),
                                                std::cos(el) * std::cos(az));
        }
        if (right && input.panning) {
            glm::vec3 f = glm::normalize(-off), r = glm::normalize(glm::cross(f, c.up));
            glm::vec3 u = glm::cross(r, f);
            glm::vec3 move =
                (-float(x - input.lastX) * r + float(y - input.lastY) * u) * dist * 0.002f;
            c.eye += move;
            c.target += move;
        }
        if (input.wheel != 0.0) {
            c.eye = c.target + off * float(std::pow(0.9, input.wheel));
            input.wheel = 0.0;
        }
        input.orbiting = left, input.panning = right, input.lastX = x, input.lastY = y;
        // Scripted spin: the first frame shows the view as loaded, as for a user.
        if (cfg.spinDegrees != 0.0f && frame >= 1 &&
            (cfg.spinFrames < 0 || frame <= cfg.spinFrames)) {
            glm::vec3 rel = c.eye - c.target;
            float ang = cfg.spinDegrees * 3.14159265f / 180.0f;
            float ca = std::cos(ang), sa = std::sin(ang);
            c.eye = c.target + glm::vec3(ca * rel.x + sa * rel.z, rel.y, -sa * rel.x + ca * rel.z);
        }
        bool keyS = glfwGetKey(window, GLFW_KEY_S) == GLFW_PRESS;
        bool keyR = glfwGetKey(window, GLFW_KEY_R) == GLFW_PRESS;
        bool keyF = glfwGetKey(window, GLFW_KEY_F) == GLFW_PRESS;
        if (keyF && !prevF)
            settings.camera = home;
        wantShot = wantShot || (keyS && !prevS);
        bool reload = keyR && !prevR;
        prevS = keyS, prevR = keyR, prevF = keyF;
        if (!cfg.watchFile.empty() && mtime(cfg.watchFile) != watched) {
            watched = mtime(cfg.watchFile);
            reload = true;
        }
        if (reload) {
            auto again = cfg.load();
            if (!again) {
                std::fprintf(stderr, "vkhair: %s (keeping the last good scene)\n",
                             again.error().message.c_str());
            } else {
                Camera keep = settings.camera;
                (*renderer)->setScene(*again);
                sceneDirty = true;
                // What the panel edits starts again from the reloaded scene.
                baseClusters = again->clusters;
                clusterMaterials = again->clusterMaterials;
                clusterTextures = again->clusterTextures;
                textures = again->textures;
                textureNames = again->textureNames;
                editTexture = 0;
                recipe = recipeOf(textures[0]);
                radiusScale = 1.0f;
                clusterTension = baseClusters.empty() ? 0.0f : float(baseClusters[0].shape.tension);
                settings = again->settings;
                settings.camera = keep;
                shadowLights = again->settings.lights;
                haveShadows = !again->shadows.empty();
                shadowMeshes = again->meshes;
                meshKey = again->meshKey;
                std::fprintf(stderr, "vkhair view: reloaded %s\n",
                             cfg.watchFile.empty() ? "the scene" : cfg.watchFile.c_str());
            }
        }

        // Render at the swapchain's size (a third of it while the view moves),
        // then blit to the swapchain image.
        auto now = std::chrono::steady_clock::now();
        if (c.eye != lastEye || c.target != lastTarget)
            lastMove = now;
        lastEye = c.eye, lastTarget = c.target;
        // Moving until the camera has held still for kStillSeconds: long
        // enough to bridge frames without input during a drag.
        bool moving = std::chrono::duration<double>(now - lastMove).count() < kStillSeconds;
        uint32_t div = moving ? 3u : 1u;
        settings.width = std::max(1u, sc.extent.width / div);
        settings.height = std::max(1u, sc.extent.height / div);
        // While moving, meshes may be a coarser level of detail (a pixel of
        // error at the reduced resolution); still frames use the full mesh, so
        // they equal `vkhair render`.
        settings.meshLodPixels = moving ? kMovingMeshLodPixels : 0.0f;
        settings.fullListStats = exactStats;
        if (settings.shadows && !baseClusters.empty() &&
            (!haveShadows || !(settings.lights == shadowLights)) && !ImGui::IsAnyItemActive()) {
            rebuildShadows();
            sceneDirty = true;
        }
        const bool rendered = sceneDirty || !lastRendered || !(settings == *lastRendered);
        if (rendered) {
            (*renderer)->render(settings, VolumePlacement::standing(), &st, false);
            lastRendered = settings;
            sceneDirty = false;
        }
        // Recreate the swapchain between frames, never with an image acquired.
        {
            int fw = 0, fh = 0;
            glfwGetFramebufferSize(window, &fw, &fh);
            if (fw > 0 && fh > 0 &&
                (uint32_t(fw) != sc.extent.width || uint32_t(fh) != sc.extent.height))
                recreate = true;
        }
        if (recreate) {
            recreate = false;
            d.waitIdle();
            Swapchain next = makeSwapchain(d, surface, window, sc.handle);
            destroyTargets(d.device(), sc);
            vkDestroySwapchainKHR(d.device(), sc.handle, nullptr);
            sc = next;
            makeTargets(d.device(), sc, uiPass);
            ImGui_ImplVulkan_SetMinImageCount(2);
            continue; // render the next frame at the new size
        }
        uint32_t index = 0;
        VkResult ar = vkAcquireNextImageKHR(d.device(), sc.handle, UINT64_MAX, acquired,
                                            VK_NULL_HANDLE, &index);
        if (ar == VK_ERROR_OUT_OF_DATE_KHR) {
            // Nothing was acquired and the semaphore is unsignalled: start over.
            recreate = true;
            continue;
        }
        if (ar == VK_SUBOPTIMAL_KHR)
            recreate = true; // still presentable: finish this frame first
        else
            VK_CHECK(ar);
        VkCommandBuffer cmd = d.beginCommands();
        VkImage dst = sc.images[index];
        transitionImage(cmd, dst, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_BLIT_BIT,
                        VK_ACCESS_2_TRANSFER_WRITE_BIT);
        VkImage src = (*renderer)->outputImage();
        transitionImage(cmd, src, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                        VK_ACCESS_2_TRANSFER_READ_BIT);
        VkImageBlit blit{};
        blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        blit.srcOffsets[1] = {int32_t(settings.width), int32_t(settings.height), 1};
        blit.dstOffsets[1] = {int32_t(sc.extent.width), int32_t(sc.extent.height), 1};
        vkCmdBlitImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                       div > 1 ? VK_FILTER_LINEAR : VK_FILTER_NEAREST);
        transitionImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                        VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        // The panel on top; the pass leaves the image ready to present.
        VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
        rb.renderPass = uiPass;
        rb.framebuffer = sc.framebuffers[index];
        rb.renderArea = {{0, 0}, sc.extent};
        vkCmdBeginRenderPass(cmd, &rb, VK_SUBPASS_CONTENTS_INLINE);
        ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
        vkCmdEndRenderPass(cmd);
        VK_CHECK(vkEndCommandBuffer(cmd));
        VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
        VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        si.waitSemaphoreCount = 1;
        si.pWaitSemaphores = &acquired;
        si.pWaitDstStageMask = &waitStage;
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmd;
        VK_CHECK(vkQueueSubmit(d.queue(), 1, &si, VK_NULL_HANDLE));
        d.waitIdle(); // one frame in flight: simple and enough for a CPU driver
        VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
        pi.swapchainCount = 1;
        pi.pSwapchains = &sc.handle;
        pi.pImageIndices = &index;
        VkResult pr = vkQueuePresentKHR(d.queue(), &pi);
        if (pr == VK_SUBOPTIMAL_KHR || pr == VK_ERROR_OUT_OF_DATE_KHR)
            recreate = true;
        else
            VK_CHECK(pr);
        d.freeCommands(cmd);

        ++frame;
        if (moving) {
            refinePending = true;
        } else if (refinePending) {
            refinePending = false;
            ++stops;
            refineSecs = std::max(
                refineSecs,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - lastMove).count());
        }
        if (cfg.resizeWidth > 0 && frame == std::max(1, cfg.frames / 2))
            glfwSetWindowSize(window, int(cfg.resizeWidth), int(cfg.resizeHeight));
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fps = frame / std::max(secs, 1e-6);
        // Rates of the frames that rendered (an unchanged view is only presented).
        if (rendered && moving)
            ++movingFrames,
                movingSecs +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - now).count();
        else if (rendered)
            ++stillFrames,
                stillSecs +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - now).count();
        idle = !rendered;
        if (rendered)
            lastFrameSecs =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - now).count();
        char title[256];
        std::snprintf(
            title, sizeof title,
            "vkhair view%s — %.1f fps, GPU %.1f ms (append %.1f, resolve %.1f), %s%llu frags, "
            "longest %s %u, %u bucket(s)",
            moving ? " (moving: 1/3 resolution)" : "",
            lastFrameSecs > 0.0 ? 1.0 / lastFrameSecs : 0.0, st.gpuMs, st.appendMs, st.resolveMs,
            exactStats ? "" : "~",
            (unsigned long long)(exactStats ? st.fragments : st.fragmentInvocations),
            exactStats ? "list" : "walked", st.longestList, st.buckets);
        glfwSetWindowTitle(window, title);
        if (wantShot) {
            wantShot = false;
            settings.width = sc.extent.width, settings.height = sc.extent.height;
            screenshot(cfg.screenshot.empty() ? "vkhair-screenshot.png" : cfg.screenshot);
        }
        if (cfg.frames > 0 && frame >= cfg.frames) {
            settings.width = sc.extent.width, settings.height = sc.extent.height;
            if (!cfg.screenshot.empty() && !screenshot(cfg.screenshot))
                exitCode = 1;
            std::fprintf(stderr,
                         "vkhair view: %d frames, %.1f fps (rendered — moving: %d frames at "
                         "%.1f fps, a third of the resolution; still: %d frames at %.1f fps; "
                         "the rest unchanged, presented again)\n",
                         frame, fps, movingFrames, movingFrames / std::max(movingSecs, 1e-9),
                         stillFrames, stillFrames / std::max(stillSecs, 1e-9));
            if (stops > 0)
                std::fprintf(stderr,
                             "vkhair view: full resolution %.3f s after the camera stopped "
                             "(worst of %d stop(s))\n",
                             refineSecs, stops);
            break;
        }
    }
    d.waitIdle();
    if (bakeJob.valid())
        bakeJob.wait();
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    vkDestroyDescriptorPool(d.device(), uiPool, nullptr);
    destroyTargets(d.device(), sc);
    vkDestroyRenderPass(d.device(), uiPass, nullptr);
    vkDestroySemaphore(d.device(), acquired, nullptr);
    vkDestroySwapchainKHR(d.device(), sc.handle, nullptr);
    vkDestroySurfaceKHR(d.instance(), surface, nullptr);
    glfwDestroyWindow(window);
    renderer->reset();
    if (cfg.validate && d.validationMessages() > 0) {
        std::fprintf(stderr, "vkhair view: %u validation messages\n", d.validationMessages());
        return 1;
    }
    return exitCode;
}

} // namespace vkh
