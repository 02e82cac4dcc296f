#include "engine/cli/render_flags.h"

#include "engine/scene/close_up_strands.h"
#include "engine/scene/strand_model_scene.h"
#include "texelgen/fzt_file.h"

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <sstream>

namespace vkh {

namespace {

Result<std::vector<float>> parseFloats(const std::string& flag, const std::string& s, size_t n) {
    std::vector<float> v;
    std::stringstream ss(s);
    std::string part;
    while (std::getline(ss, part, ',')) {
        char* end = nullptr;
        float f = std::strtof(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(f))
            return makeError(flag, ": '", s, "' is not a list of ", n, " numbers");
        v.push_back(f);
    }
    if (v.size() != n)
        return makeError(flag, ": expected ", n, " comma-separated numbers, got '", s, "'");
    return v;
}

Result<glm::vec3> vec3Flag(const std::string& flag, const std::string& s) {
    auto v = parseFloats(flag, s, 3);
    if (!v)
        return v.error();
    return glm::vec3((*v)[0], (*v)[1], (*v)[2]);
}

} // namespace

Result<std::pair<uint32_t, uint32_t>> parseSize(const std::string& flag, const std::string& text) {
    unsigned w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%ux%u%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > 16384 ||
        h > 16384)
        return makeError(flag, ": expected WxH with each in 1..16384, got '", text, "'");
    return std::pair<uint32_t, uint32_t>(w, h);
}

namespace {

// Every number a flag gives is finite (CLI11 reads "nan" and "inf" as floats).
Status checkFinite(const RenderFlags& s) {
    const std::pair<const char*, double> values[] = {
        {"--azimuth", s.azimuth},
        {"--elevation", s.elevation},
        {"--distance", s.distance},
        {"--fov", s.fov},
        {"--ambient", s.ambient},
        {"--kd", s.kd},
        {"--ks", s.ks},
        {"--exponent", s.exponent},
        {"--density-scale", s.densityScale},
        {"--lobe-shift", s.lobeShift},
        {"--lobe-width", s.lobeWidth},
        {"--transmission", s.transmission},
        {"--slice-spacing", s.sliceSpacing},
        {"--alpha-cutoff", s.alphaCutoff},
        {"--mesh-lod-pixels", s.meshLodPixels},
        {"--strand-lod-pixels", s.strandLodPixels},
        {"--cluster-strand-pixels", s.clusterStrandPixels},
        {"--node-pool-mib", s.nodePoolMiB},
        {"--slice-degrees", s.sliceDegrees},
        {"--cluster-slice-pixels", s.slicePixels},
        {"--cluster-span-pixels", s.spanPixels},
        {"--spin", s.spin}};
    for (const auto& [flag, v] : values)
        if (!std::isfinite(v))
            return makeError(flag, ": must be a finite number, got ", v);
    return {};
}

Result<Camera> cameraFlags(const RenderFlags& s) {
    auto target = vec3Flag("--target", s.target);
    if (!target)
        return target.error();
    if (!(s.distance > 0.0f))
        return makeError("--distance: must be > 0, got ", s.distance);
    if (!(s.fov > 1.0f && s.fov < 179.0f))
        return makeError("--fov: must be in (1, 179) degrees, got ", s.fov);
    Camera c = Camera::orbit(*target, s.azimuth, s.elevation, s.distance);
    if (!s.eye.empty()) {
        auto eye = vec3Flag("--eye", s.eye);
        if (!eye)
            return eye.error();
        c.eye = *eye;
    }
    auto up = vec3Flag("--up", s.up);
    if (!up)
        return up.error();
    c.up = *up;
    c.fovYDegrees = s.fov;
    if (glm::length(c.target - c.eye) < 1e-6f)
        return makeError("--eye: the eye must differ from the target");
    if (glm::length(glm::cross(glm::normalize(c.target - c.eye), c.up)) < 1e-4f)
        return makeError("--up: must not be zero or along the view direction, got ", c.up.x, ",",
                         c.up.y, ",", c.up.z);
    return c;
}

Result<std::vector<Light>> lightFlags(const RenderFlags& s) {
    std::vector<Light> out;
    for (std::string spec : s.lights) {
        // kind:x,y,z[:r,g,b][:noshadow]
        const std::string noShadow = ":noshadow";
        const bool unshadowed =
            spec.size() > noShadow.size() &&
            spec.compare(spec.size() - noShadow.size(), noShadow.size(), noShadow) == 0;
        if (unshadowed)
            spec.resize(spec.size() - noShadow.size());
        auto c1 = spec.find(':');
        std::string kind = spec.substr(0, c1);
        if (c1 == std::string::npos || (kind != "dir" && kind != "point"))
            return makeError("--light: expected dir:X,Y,Z[:R,G,B] or point:X,Y,Z[:R,G,B], got '",
                             spec, "'");
        auto c2 = spec.find(':', c1 + 1);
        auto vec = vec3Flag("--light", spec.substr(c1 + 1, c2 - c1 - 1));
        if (!vec)
            return vec.error();
        Light l;
        l.point = kind == "point";
        l.vector = *vec;
        l.shadow = !unshadowed;
        if (!l.point && glm::length(l.vector) < 1e-6f)
            return makeError("--light: a direction cannot be zero");
        if (c2 != std::string::npos) {
            auto col = vec3Flag("--light", spec.substr(c2 + 1));
            if (!col)
                return col.error();
            l.color = *col;
        }
        out.push_back(l);
    }
    if (out.size() > VKH_MAX_LIGHTS)
        return makeError("--light: at most ", VKH_MAX_LIGHTS, " lights");
    return out;
}

Status shadingFlags(const RenderFlags& s, Shading& sh) {
    if (!s.hairColor.empty()) {
        auto c = vec3Flag("--hair-color", s.hairColor);
        if (!c)
            return c.error();
        sh.hairColor = *c;
    }
    // One way to say "given" for every flag (a negative value once meant
    // "not given", so --ambient -1 was ignored without a word).
    const auto given = [&](const char* f) { return s.given.count(f) > 0; };
    if (given("--ambient"))
        sh.ambient = s.ambient;
    if (given("--kd"))
        sh.kd = s.kd;
    if (given("--ks"))
        sh.ks = s.ks;
    if (given("--exponent"))
        sh.exponent = s.exponent;
    if (given("--density-scale"))
        sh.densityScale = s.densityScale;
    if (!s.hairModel.empty())
        sh.model = s.hairModel == "lobes" ? Shading::Model::kLobes : Shading::Model::kKajiyaKay;
    sh.lobeShiftDegrees = s.lobeShift;
    sh.lobeWidthDegrees = s.lobeWidth;
    sh.transmission = s.transmission;
    return {};
}

} // namespace

Result<RenderSettings> toRenderSettings(const RenderFlags& s) {
    if (auto ok = checkFinite(s); !ok)
        return ok.error();
    RenderSettings r;
    auto size = parseSize("--size", s.size);
    if (!size)
        return size.error();
    r.width = size->first, r.height = size->second;
    r.supersample = s.antialias;
    auto camera = cameraFlags(s);
    if (!camera)
        return camera.error();
    r.camera = *camera;
    if (!s.lights.empty()) {
        auto lights = lightFlags(s);
        if (!lights)
            return lights.error();
        r.lights = *lights;
    }
    if (auto ok = shadingFlags(s, r.shading); !ok)
        return ok.error();
    r.sliceSpacing = s.sliceSpacing;
    r.clusterSliceDegrees = s.sliceDegrees;
    r.clusterSlicePixels = s.slicePixels;
    r.clusterSpanPixels = s.spanPixels;
    r.clusterSliceMerge = s.mergeSlices;
    r.shadows = s.shadows == "on";
    r.shadowResolution = s.shadowResolution;
    r.alphaCutoff = s.alphaCutoff;
    r.meshLodPixels = s.meshLodPixels;
    r.strandLodPixels = s.strandLodPixels;
    r.nodePoolBytes = uint64_t(s.nodePoolMiB * 1024.0 * 1024.0);
    if (s.background == "transparent") {
        r.background = glm::vec4(0.0f);
    } else {
        auto bg = parseFloats("--background", s.background, 4);
        if (!bg)
            return bg.error();
        r.background = glm::vec4((*bg)[0], (*bg)[1], (*bg)[2], (*bg)[3]);
    }
    return r;
}

// Scene values first, then whatever the command line names explicitly.
Result<RenderSettings> mergeSceneSettings(const RenderFlags& s, RenderSettings scene) {
    auto flags = toRenderSettings(s);
    if (!flags)
        return flags.error();
    RenderSettings r = scene;
    auto given = [&](const char* f) { return s.given.count(f) > 0; };
    if (given("--size"))
        r.width = flags->width, r.height = flags->height;
    if (given("--antialias"))
        r.supersample = flags->supersample;
    // Orbit flags move the scene's own camera: what is not given is kept.
    if (given("--azimuth") || given("--elevation") || given("--distance") || given("--target")) {
        glm::vec3 off = scene.camera.eye - scene.camera.target;
        float dist = glm::length(off);
        glm::vec3 target = given("--target") ? flags->camera.target : scene.camera.target;
        float az = given("--azimuth") ? s.azimuth : glm::degrees(std::atan2(off.x, off.z));
        float el = given("--elevation")
                       ? s.elevation
                       : glm::degrees(std::asin(glm::clamp(off.y / dist, -1.0f, 1.0f)));
        Camera c = Camera::orbit(target, az, el, given("--distance") ? s.distance : dist);
        r.camera.eye = c.eye, r.camera.target = c.target;
    }
    if (given("--eye"))
        r.camera.eye = flags->camera.eye;
    if (given("--up"))
        r.camera.up = flags->camera.up;
    if (given("--fov"))
        r.camera.fovYDegrees = flags->camera.fovYDegrees;
    if (given("--light"))
        r.lights = flags->lights;
    if (given("--background"))
        r.background = flags->background;
    r.sliceSpacing = flags->sliceSpacing;
    r.alphaCutoff = flags->alphaCutoff;
    r.meshLodPixels = flags->meshLodPixels;
    r.strandLodPixels = flags->strandLodPixels;
    r.nodePoolBytes = flags->nodePoolBytes;
    if (given("--slice-degrees"))
        r.clusterSliceDegrees = flags->clusterSliceDegrees;
    r.clusterSlicePixels = flags->clusterSlicePixels;
    r.clusterSpanPixels = flags->clusterSpanPixels;
    r.clusterSliceMerge = flags->clusterSliceMerge;
    if (given("--shadows"))
        r.shadows = flags->shadows;
    if (given("--shadow-resolution"))
        r.shadowResolution = flags->shadowResolution;
    // Shading flags override every hair material of the scene (each field on
    // its own; what is not given keeps the scene's value).
    for (Shading* m : [&] {
             std::vector<Shading*> all{&r.shading};
             for (Shading& x : r.materials)
                 all.push_back(&x);
             return all;
         }()) {
        if (given("--hair-color"))
            m->hairColor = flags->shading.hairColor;
        if (given("--ambient"))
            m->ambient = flags->shading.ambient;
        if (given("--kd"))
            m->kd = flags->shading.kd;
        if (given("--ks"))
            m->ks = flags->shading.ks;
        if (given("--exponent"))
            m->exponent = flags->shading.exponent;
        if (given("--density-scale"))
            m->densityScale = flags->shading.densityScale;
        if (given("--hair-model"))
            m->model = flags->shading.model;
        if (given("--lobe-shift"))
            m->lobeShiftDegrees = flags->shading.lobeShiftDegrees;
        if (given("--lobe-width"))
            m->lobeWidthDegrees = flags->shading.lobeWidthDegrees;
        if (given("--transmission"))
            m->transmission = flags->shading.transmission;
    }
    return r;
}

// What to draw: a scene (its settings merged with the flags) or a bare texture.
ShadowVolume sceneLight(const PreparedScene& scene) {
    if (!scene.settings.shadows)
        return {};
    ShadowOptions o;
    o.resolution = scene.settings.shadowResolution;
    return sceneShadowVolume(scene, scene.settings.lights, o);
}

Result<PreparedScene> loadContent(const RenderFlags& s, const RenderSettings& flags,
                                  bool sceneShadows) {
    if (s.fzt.empty() == s.scene.empty())
        return makeError("give a scene file (SCENE.json), a strand model (MODEL.hair, .data) or a "
                         "fuzzy texture (--fzt FILE.fzt), one of them");
    if (!s.scene.empty()) {
        if (s.strandWidth > 0.0 && !isStrandModelPath(s.scene))
            return makeError("--strand-width is for strand models (.hair, .data); a scene gives "
                             "its strands' width on the 'strands' node");
        auto scene = loadSceneOrModel(s.scene, s.strandWidth);
        if (!scene)
            return scene.error();
        auto ready = prepareScene(*scene, 0, !s.quiet);
        if (!ready)
            return ready.error();
        auto merged = mergeSceneSettings(s, ready->settings);
        if (!merged)
            return merged.error();
        ready->settings = *merged;
        // Close-ups as strands for one still frame only: frames of a moving
        // scene simulate every cluster, and a turntable's camera moves.
        // The flag where given, else the scene's own bound, else the flag's default.
        const float bound =
            s.given.count("--cluster-strand-pixels") || scene->clusterStrandPixels < 0.0
                ? s.clusterStrandPixels
                : float(scene->clusterStrandPixels);
        if (bound > 0.0f && s.frameRange.empty() && !ready->motion) {
            const CloseUpStats close = drawCloseUpsAsStrands(*ready, bound);
            if (!s.quiet && close.clusters > 0)
                std::fprintf(stderr,
                             "vkhair: %zu cluster%s seen close up (texture cells up to %.1f "
                             "pixels) drawn as %zu strands (--cluster-strand-pixels %g)\n",
                             close.clusters, close.clusters == 1 ? "" : "s",
                             double(close.largestCellPixels), close.strands, double(bound));
            if (!s.quiet && close.keptTooMany > 0) // the frame is still drawn
                std::fprintf(stderr, "vkhair: note: %zu clusters seen close up stay volumes: %s\n",
                             close.keptTooMany, close.why.c_str());
        }
        if (sceneShadows)
            ready->shadows = sceneLight(*ready);
        return std::move(*ready);
    }
    PreparedScene c;
    auto tex = texelgen::readFzt(s.fzt);
    if (!tex)
        return tex.error();
    c.textures.push_back(std::move(*tex));
    c.settings = flags;
    c.settings.boundsMin = glm::vec3(-0.5f), c.settings.boundsMax = glm::vec3(0.5f); // standing()
    if (c.settings.shadows) {
        ShadowOptions o;
        o.resolution = c.settings.shadowResolution;
        c.shadows = buildTextureShadowVolume(c.textures[0], VolumePlacement::standing().texToWorld,
                                             c.settings.shading.densityScale, c.settings.lights, o);
    }
    return c;
}

} // namespace vkh
