// GPU tests: clusters: slices against the CPU geometry, tiling, the atlas, bends, fades, merged
// slices, shading through the cluster's frame.
#include "shared/cluster_mapping.h"
#include "tests/engine_fixture.h"

#include <functional>

using namespace vkh;
using namespace vkh::test;

TEST_F(Engine, ClusterSlicePassMatchesTheCpuGeometry) {
    // One straight, untwisted cluster: the GPU's chords must be the CPU's
    // (engine/geometry/generalized_cylinder.h sliceStretch) for every stretch.
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 64, "height": 64},
      "camera": {"eye": [1.5, 0.2, 2], "target": [0, 0, 0]},
      "textures": {"t": {"recipe": {"resolution": 16, "roots": {"poissonDistance": 0.2}}}},
      "attributes": {"texture": "t", "repeatLength": 0.5},
      "nodes": [{"clusters": [{"points": [[0, 0.5, 0], [0.1, 0, 0.05], [0, -0.5, 0]], "radius": [0.15, 0.1]}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RenderSettings s = ready->settings;
    s.clusterSlicePixels = 0.0f; // every slice, as sliceStretch makes them
    gRenderer->render(s, VolumePlacement::standing(), nullptr);
    auto verts = gRenderer->readClusterVertices();
    GeneralizedCylinder g(ready->clusters[0].shape);
    const uint32_t stretches = uint32_t(ready->rings.stretchFirstRing.size());
    const double step = s.clusterSliceDegrees * 3.14159265358979 / 180.0;
    const uint32_t k = clusterSlicesForDegrees(s.clusterSliceDegrees);
    ASSERT_GE(verts.size(), size_t(stretches) * k * 6);
    double worst = 0.0, worstTex = 0.0;
    // Slot order: stretches sorted far to near, slices far to near within
    // each — so match each GPU quad to the CPU slice with the nearest corner.
    std::vector<glm::dvec3> cpuCorners;
    std::vector<glm::dvec3> cpuTex;
    for (uint32_t st = 0; st < stretches; ++st) {
        double u0 = double(st) / stretches, u1 = double(st + 1) / stretches;
        for (const ClusterSlice& cs : sliceStretch(g, u0, u1, glm::dvec3(s.camera.eye), step,
                                                   ready->clusters[0].attributes.repeatLength)) {
            cpuCorners.push_back(cs.corner[0]);
            cpuTex.push_back(cs.tex[0]);
        }
    }
    for (uint32_t q = 0; q < stretches * k; ++q) {
        glm::dvec3 p(verts[q * 6].world);
        double best = 1e9;
        size_t bi = 0;
        for (size_t i = 0; i < cpuCorners.size(); ++i) {
            double d = glm::length(cpuCorners[i] - p);
            if (d < best)
                best = d, bi = i;
        }
        worst = std::max(worst, best);
        // The GPU's vertex carries the unit-disk point the fragment stage maps
        // to (s, t) (shared/cluster_mapping.h); on the contour, eq. 5.9's.
        const glm::vec4 t = verts[q * 6].tex;
        const glm::dvec3 gpuTex(glm::dvec2(gpu::diskToTexture({t.x, t.y})), double(t.z));
        worstTex = std::max(worstTex, glm::length(cpuTex[bi] - gpuTex));
    }
    EXPECT_LT(worst, 2e-3);    // world units; the cluster is 0.3 across
    EXPECT_LT(worstTex, 2e-2); // texture units
    gRenderer->setClusters({});
}

TEST_F(Engine, MirroredTilesReflectAtTheirBoundary) {
    // A straight cluster across a nearly orthographic view, lit and seen
    // symmetrically about x = 0 (two lights mirrored in x), with the texture tiled four times along
    // it: x = 0 is the boundary between tiles 2 and 3 and the image's middle. Mirrored tiles make
    // the image reflect there (continuous, no seam); repeated tiles do not.
    auto sceneText = [](const char* tiling) {
        return std::string(R"({
      "format": "vkhair-scene",
      "image": {"width": 256, "height": 64, "background": [0, 0, 0, 1]},
      "camera": {"eye": [0, 0, 20], "target": [0, 0, 0], "fov": 2.5},
      "lights": [{"type": "directional", "direction": [0.6, 0.3, 1], "color": [0.7, 0.7, 0.7]},
                 {"type": "directional", "direction": [-0.6, 0.3, 1], "color": [0.7, 0.7, 0.7]}],
      "textures": {"t": {"recipe": {"resolution": 32, "seed": 3, "seeds": [{"preset": "curly"}]}}},
      "attributes": {"texture": "t", "densityScale": 2, "repeatLength": 0.3, "tiling": ")") +
               tiling + R"("},
      "nodes": [{"name": "hair", "clusters": [{"points": [[-0.6, 0, 0], [0.6, 0, 0]], "radius": 0.12}]}]})";
    };
    // (Under lights mirrored in x, Kajiya–Kay cannot tell a reflected tangent
    // from an unreflected one, so this checks density and placement; the
    // tangent reflection in hair_append.frag follows from the geometry.)
    double reflection[2] = {0, 0};
    const char* modes[2] = {"repeat", "mirror"};
    for (int i = 0; i < 2; ++i) {
        auto ready = loadIntoRenderer(sceneText(modes[i]));
        ASSERT_TRUE(ready);
        RgbaImage img = gRenderer->render(ready->settings, VolumePlacement::standing(), nullptr);
        // A tile is 0.3 of the image's 2·20·tan 1.25°·4 = 3.49 width: 22 columns.
        const uint32_t mid = img.width / 2, tile = 20;
        double sum = 0.0, lum = 0.0;
        for (uint32_t y = 0; y < img.height; ++y)
            for (uint32_t k = 0; k < tile; ++k) {
                glm::vec4 a = img.at(mid + k, y), b = img.at(mid - 1 - k, y);
                sum += std::abs((a.r + a.g + a.b) - (b.r + b.g + b.b));
                lum += (a.r + a.g + a.b);
            }
        ASSERT_GT(lum, 0.0);
        reflection[i] = sum / lum; // relative to the brightness there
    }
    gRenderer->setClusters({});
    EXPECT_LT(reflection[1], 0.25 * reflection[0])
        << "mirror " << reflection[1] << ", repeat " << reflection[0];
    EXPECT_LT(reflection[1], 0.05);
}

TEST_F(Engine, ClustersEachDrawTheirOwnFuzzyTexture) {
    // Two clusters side by side with different textures (and resolutions:
    // the smaller sits in a corner of the atlas). Each half of the image must
    // equal that cluster rendered alone with its texture, and the textures
    // must matter.
    auto sceneText = [](const char* left, const char* right) {
        std::string nodes;
        if (left)
            nodes +=
                std::string(R"({"name": "l", "attributes": {"texture": ")") + left +
                R"("}, "clusters": [{"points": [[-0.5, -0.5, 0], [-0.5, 0.5, 0]], "radius": 0.2}]})";
        if (right)
            nodes +=
                std::string(left ? ", " : "") + R"({"name": "r", "attributes": {"texture": ")" +
                right +
                R"("}, "clusters": [{"points": [[0.5, -0.5, 0], [0.5, 0.5, 0]], "radius": 0.2}]})";
        return std::string(R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 64, "background": [0, 0, 0, 1]},
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fov": 30},
      "lights": [{"type": "directional", "direction": [0.3, 0.5, 1], "color": [1, 1, 1]}],
      "textures": {"curly": {"recipe": {"resolution": 32, "seed": 4, "seeds": [{"preset": "curly"}]}},
                   "straight": {"recipe": {"resolution": 24, "seed": 4, "seeds": [{"preset": "straight"}]}}},
      "attributes": {"densityScale": 2},
      "nodes": [)") +
               nodes + "]}";
    };
    auto render = [&](const std::string& text, size_t* textures) {
        auto ready = loadIntoRenderer(text);
        if (!ready)
            return RgbaImage();
        if (textures)
            *textures = ready->textures.size();
        return gRenderer->render(ready->settings, VolumePlacement::standing(), nullptr);
    };
    size_t count = 0;
    RgbaImage both = render(sceneText("curly", "straight"), &count);
    EXPECT_EQ(count, 2u);
    RgbaImage left = render(sceneText("curly", nullptr), nullptr);
    RgbaImage right = render(sceneText(nullptr, "straight"), nullptr);
    RgbaImage wrong = render(sceneText(nullptr, "curly"), nullptr);
    gRenderer->setClusters({});
    auto half = [](const RgbaImage& img, bool rightHalf) {
        RgbaImage h(img.width / 2, img.height);
        for (uint32_t y = 0; y < img.height; ++y)
            for (uint32_t x = 0; x < h.width; ++x)
                h.at(x, y) = img.at(x + (rightHalf ? h.width : 0), y);
        return h;
    };
    EXPECT_LT(compareImages(half(both, false), half(left, false), 1e-3).maxError, 1e-3);
    EXPECT_LT(compareImages(half(both, true), half(right, true), 1e-3).maxError, 1e-3);
    EXPECT_GT(compareImages(half(both, true), half(wrong, true), 0.02).rmse, 0.01);
}

TEST_F(Engine, ATextureInTheAtlassNextColumnDrawsAsItDoesAlone) {
    // 21 empty textures 200 cells tall fill more than lavapipe's 4096-texel
    // column, so the curly texture after them starts another: a cluster
    // drawing it must look as the same cluster with the texture alone.
    texelgen::FuzzyTexture curly = bake("curly", 4, 32), empty;
    empty.nx = empty.ny = 1, empty.nz = 200;
    empty.density.assign(200, 0);
    empty.tangent.assign(200, {0, 0, 0, 0});
    std::vector<const texelgen::FuzzyTexture*> many(21, &empty);
    many.push_back(&curly);
    auto l = planVolumeAtlas(many, gDevice->properties().limits.maxImageDimension3D,
                             gDevice->maxAllocation());
    ASSERT_TRUE(l) << l.error().message;
    ASSERT_GT(l->origins.back().x, 1u) << "the curly texture should start a column";
    ASSERT_TRUE(gRenderer->checkVolumes(many));
    SceneCluster c;
    c.shape.trajectory = {{0, -0.5, 0}, {0, 0.5, 0}};
    c.shape.rootRadius = c.shape.tipRadius = 0.2;
    RenderSettings s = smallFrame(64, 64);
    s.drawVolumeBox = false;
    s.shadows = false;
    s.background = glm::vec4(0.0f);
    s.camera.eye = {0, 0, 3};
    gRenderer->setShadowVolume(nullptr);
    gRenderer->setVolumes(many);
    gRenderer->setClusters(
        buildClusterRings({c}, {0}, {21}, {1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u,
                                           1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 32u}));
    const RgbaImage inColumn = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    gRenderer->setVolume(curly);
    gRenderer->setClusters(buildClusterRings({c}, {0}, 32));
    const RgbaImage alone = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    gRenderer->setClusters({});
    double alpha = 0;
    for (const glm::vec4& p : alone.pixels)
        alpha += p.a;
    EXPECT_GT(alpha, 200.0); // the cluster is in the picture
    EXPECT_LT(compareImages(inColumn, alone, 1e-3).maxError, 2e-3);
}

// A bent cluster (wide axis curved, as growth lays one round the head): every
// GPU slice, cut into pieces across, starts and ends on the CPU's bent
// contour at the same points and texture coordinates as sliceStretch says.
TEST_F(Engine, BentClusterSlicesFollowTheBentContour) {
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 64, "height": 64},
      "camera": {"eye": [1.2, 0.9, 1.6], "target": [0, 0, 0]},
      "textures": {"t": {"recipe": {"resolution": 16, "roots": {"poissonDistance": 0.2}}}},
      "attributes": {"texture": "t", "repeatLength": 0.5},
      "nodes": [{"clusters": [{"points": [[0, 0.5, 0], [0.05, 0, 0.02], [0, -0.5, 0]],
                               "radius": 0.05, "aspect": 4, "bend": 5}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RenderSettings s = ready->settings;
    s.clusterSlicePixels = 0.0f;
    FrameStats st;
    gRenderer->render(s, VolumePlacement::standing(), &st);
    EXPECT_GT(st.nodes, 0u);
    auto verts = gRenderer->readClusterVertices();
    GeneralizedCylinder g(ready->clusters[0].shape);
    const auto& rings = ready->rings;
    const uint32_t stretches = uint32_t(rings.stretchFirstRing.size());
    const double step = s.clusterSliceDegrees * 3.14159265358979 / 180.0;
    const uint32_t k = clusterSlicesForDegrees(s.clusterSliceDegrees);
    std::vector<glm::dvec3> cpu;
    for (uint32_t i = 0; i < stretches; ++i)
        for (const ClusterSlice& cs :
             sliceStretch(g, double(i) / stretches, double(i + 1) / stretches,
                          glm::dvec3(s.camera.eye), step, 0.5))
            cpu.insert(cpu.end(), {cs.corner[0], cs.corner[1]});
    auto nearest = [&](glm::dvec3 p) {
        double best = 1e9;
        for (glm::dvec3 c : cpu)
            best = std::min(best, glm::length(c - p));
        return best;
    };
    // Slots: stretches sorted far to near, each k slices of P pieces (the
    // same P for every stretch of this uniform cluster).
    const uint32_t pieces = clusterSlicePieces(rings.rings[0], rings.rings[1]);
    ASSERT_GT(pieces, 1u); // the bend is strong enough to need pieces
    ASSERT_GE(verts.size(), size_t(stretches) * k * pieces * 6);
    // Where each stretch's slices start (stretches seen end-on also have
    // disks after their slices), as the engine planned them.
    const StretchPlan plan = planStretches(ClusterStretches::from(rings), s, 0.0f);
    double worst = 0.0, sagSeen = 0.0;
    for (uint32_t q = 0; q < stretches * k; ++q) {
        const size_t slot = plan.perStretch[q / k].y + size_t(q % k) * pieces;
        const gpu::SliceVertex* first = &verts[slot * 6];
        const gpu::SliceVertex* last = first + size_t(pieces - 1) * 6;
        glm::dvec3 a(first[0].world), b(last[1].world);
        worst = std::max({worst, nearest(a), nearest(b)});
        // Mid-chord, the bent slice leaves the straight chord.
        glm::dvec3 mid(first[size_t(pieces / 2) * 6].world);
        glm::dvec3 ab = b - a;
        double t = glm::dot(mid - a, ab) / std::max(1e-12, glm::dot(ab, ab));
        sagSeen = std::max(sagSeen, glm::length(mid - (a + t * ab)));
    }
    EXPECT_LT(worst, 2e-3); // world units; the cluster is 0.4 wide
    // The widest chord sags by bend·(aspect·r)²/2 = 5·0.2²/2 = 0.1 at its middle.
    EXPECT_GT(sagSeen, 0.05);
    gRenderer->setClusters({});
}

// Colour means what it says: an opaque straight lock across a white key
// light, seen from the light, specular off, unshadowed, averages to its
// hairColor (ambient + Kd = 1 by default).
TEST_F(Engine, ALockUnderAWhiteKeyLightAveragesToItsColour) {
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 96, "background": [0, 0, 0, 0]},
      "camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "fov": 30},
      "lights": [{"type": "directional", "direction": [0, 0, 1], "color": [1, 1, 1]}],
      "textures": {"t": {"recipe": {"resolution": 32, "seed": 3, "seeds": [{"preset": "straight"}]}}},
      "attributes": {"texture": "t", "repeatLength": 0.5, "hairColor": [0.3, 0.18, 0.08], "ks": 0,
                     "densityScale": 6},
      "nodes": [{"clusters": [{"points": [[0, 0.4, 0], [0, 0, 0], [0, -0.4, 0]], "radius": 0.12}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RgbaImage img = gRenderer->render(ready->settings, VolumePlacement::standing(), nullptr);
    glm::dvec3 sum(0.0);
    size_t n = 0;
    for (const glm::vec4& p : img.pixels)
        if (p.a > 0.98f) // premultiplied: colour / alpha is the hair's own
            sum += glm::dvec3(glm::vec3(p) / p.a), ++n;
    ASSERT_GT(n, 500u);
    glm::dvec3 mean = sum / double(n), want(0.3, 0.18, 0.08);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(mean[c], want[c], 0.04 * want[c]) << c;
    gRenderer->setClusters({});
}

// A texel's tangent is in the texture's unit cube; the cluster stretches the
// cube 2·radius across and repeatLength along, and the tangent must turn as
// the strands do. Strands slanting 0.3 across per unit up the texture, on a
// cluster 0.1 wide tiled every 0.25, slant 0.12 in the world: lit along the
// axis, Kajiya–Kay's diffuse sin(t, l) is 0.119 (through an orthonormal
// frame they would slant 0.3, and shade 0.287).
TEST_F(Engine, ALocksTangentsSlantAsItsTextureIsStretched) {
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 96, "background": [0, 0, 0, 0]},
      "camera": {"eye": [0, 0, 1.6], "target": [0, 0, 0], "fov": 30},
      "lights": [{"type": "directional", "direction": [0, 1, 0], "color": [1, 1, 1]}],
      "textures": {"t": {"recipe": {"resolution": 32, "seed": 3,
                                    "seeds": [{"points": [[0, 0, 0], [0.3, 0, 1]], "tension": 0}]}}},
      "attributes": {"texture": "t", "repeatLength": 0.25, "hairColor": [1, 1, 1], "ks": 0,
                     "ambient": 0, "kd": 1, "densityScale": 6},
      "nodes": [{"clusters": [{"points": [[0, 0.4, 0], [0, 0, 0], [0, -0.4, 0]], "radius": 0.05}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RgbaImage img =
        gRenderer->render(unshadowedFrame(*ready), VolumePlacement::standing(), nullptr);
    // Over the middle of each tile: within a quarter tile of a seam the
    // tangents turn towards the axis (hair_append.frag, filteredTangent).
    // Row r shows y = (48 − r) / px; the tiles start at the root, y = 0.4.
    const double px = 48.0 / std::tan(glm::radians(15.0)) / 1.6;
    double sum = 0.0;
    size_t n = 0;
    for (uint32_t y = 0; y < img.height; ++y) {
        const double along = (0.4 - (48.0 - (double(y) + 0.5)) / px) / 0.25;
        const double z = along - std::floor(along);
        if (z < 0.3 || z > 0.7)
            continue;
        for (uint32_t x = 0; x < img.width; ++x)
            if (const glm::vec4 p = img.at(x, y); p.a > 0.9f)
                sum += double(p.g / p.a), ++n;
    }
    ASSERT_GT(n, 60u);
    EXPECT_NEAR(sum / double(n), 0.12 / std::sqrt(1.0 + 0.12 * 0.12), 0.02);
    gRenderer->setClusters({});
}

// Seen along its axis, a cluster's chord slices turn edge-on and would show
// as comb stripes; its cross-section disks keep the image smooth: a uniform
// lock seen end-on has no jumps between neighbouring pixels.
TEST_F(Engine, AClusterSeenEndOnHasNoCombStripes) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    showUniformLock(uniform, {0, 0, -1}, {0, 0, 1});
    RenderSettings s = smallFrame(96, 96);
    s.drawVolumeBox = false;
    s.shading.densityScale = 0.05f;
    s.background = glm::vec4(0.0f); // alpha is then the hair's coverage
    s.camera.eye = {0.15f, 0.1f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 30.0f;
    FrameStats st;
    RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), &st);
    // Within the lock's middle (well inside its silhouette), the largest jump
    // in coverage between neighbouring lines of pixels, averaged along the
    // line: a comb stripe is a straight line of jumps. (Pixel by pixel the
    // coverage varies: seen end-on, the ray runs through the tip, whose
    // columns end one by one, shared/cluster_fades.h.)
    double jump = 0.0, sum = 0.0;
    int n = 0;
    for (uint32_t i = 42; i < 54; ++i) {
        double across = 0.0, down = 0.0;
        for (uint32_t j = 42; j < 54; ++j) {
            across += double(img.at(i + 1, j).a - img.at(i, j).a) / 12.0;
            down += double(img.at(j, i + 1).a - img.at(j, i).a) / 12.0;
            sum += img.at(i, j).a;
            ++n;
        }
        jump = std::max({jump, std::fabs(across), std::fabs(down)});
    }
    (void)writeImage(outDir() + "/end_on_lock.png", img);
    std::printf("end-on lock: mean alpha %.3f, largest jump between neighbouring lines %.4f\n",
                sum / n, jump);
    EXPECT_GT(sum / n, 0.2); // the lock is there
    EXPECT_LT(jump, 0.02);
    // Over a transparent background, hair covers exactly the pixels with any
    // opacity: the pixels whose lists hold a node, as the stats count them.
    size_t covered = 0;
    for (const auto& p : img.pixels)
        covered += p.a > 0.0f;
    EXPECT_GT(covered, 500u);
    EXPECT_EQ(st.hairPixels, covered);
    gRenderer->setClusters({});
}

// A texel lies at one place in its cluster whichever way the cluster is
// seen (shared/cluster_mapping.h): a texture whose only hair is one column
// at (s, t) = (27, 19)/32 + half a cell, a straight lock seen from eight
// directions round its axis. Each view's coverage centroid across the lock
// is that column's place by the export's mapping (its Chebyshev radius and
// eq. 5.9's angle), projected. (The thesis's chords carried (s, t)
// linearly across each slice, so the column moved across the lock with the
// view: by up to 6.6 px, 0.04 of the lock's 0.6, here.)
TEST_F(Engine, ATexelLiesAtTheSamePlaceFromEverySide) {
    texelgen::FuzzyTexture t;
    t.nx = t.ny = t.nz = 32;
    t.density.assign(t.cells(), texelgen::floatToHalf(0.0f));
    t.tangent.assign(t.cells(), {0, 0, 127, 127});
    const uint32_t cx = 27, cy = 19;
    for (uint32_t z = 0; z < t.nz; ++z)
        t.density[t.index(cx, cy, z)] = texelgen::floatToHalf(4.0f);
    SceneCluster c;
    c.shape.trajectory = {{0, -1, 0}, {0, 1, 0}};
    c.shape.rootRadius = c.shape.tipRadius = 0.3;
    c.attributes.repeatLength = 2.0;
    c.attributes.tiling = HairAttributes::Tiling::kOnce;
    gRenderer->setVolumes({&t});
    gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
    // The column's place: (s, t) at its cell's centre, to the disk point
    // ρ·(cos θ, sin θ) — θ from the boundary point on the side |s − ½| ≥ |t − ½|.
    const glm::dvec2 st((cx + 0.5) / 32.0, (cy + 0.5) / 32.0), d = st - 0.5;
    const double rho = 2.0 * std::max(std::fabs(d.x), std::fabs(d.y));
    ASSERT_GT(std::fabs(d.x), std::fabs(d.y)); // the +s side: θ = (π/4)·2(t − ½)/ρ
    const double theta = 3.14159265358979 / 4.0 * (2.0 * d.y / rho);
    GeneralizedCylinder g(c.shape);
    const Frame f = g.frameAt(0.5);
    const glm::dvec3 column =
        f.origin + 0.3 * rho * (std::cos(theta) * f.normal + std::sin(theta) * f.binormal);
    RenderSettings s = smallFrame(160, 96);
    s.drawVolumeBox = false;
    s.background = glm::vec4(0.0f); // alpha is the column's coverage
    s.shading.densityScale = 1.0f;
    s.clusterSlicePixels = 0.0f;
    double worst = 0.0;
    for (int view = 0; view < 8; ++view) {
        const double az = (view + 0.3) * 3.14159265358979 / 4.0;
        const glm::dvec3 eye(20.0 * std::sin(az), 0.0, 20.0 * std::cos(az));
        s.camera.eye = glm::vec3(eye);
        s.camera.target = {0, 0, 0};
        s.camera.fovYDegrees = 1.6f; // 0.56 across 96 rows: 171 px a unit
        const RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), nullptr);
        if (view == 2)
            (void)writeImage(outDir() + "/texel_place.png", img);
        const glm::dvec3 right = glm::normalize(glm::cross(-eye, glm::dvec3(0, 1, 0)));
        const double pxPerUnit = 48.0 / (glm::length(eye) * std::tan(glm::radians(0.8)));
        const double want = 80.0 + glm::dot(column, right) * pxPerUnit - 0.5;
        // Coverage-weighted mean column over the middle rows.
        double sum = 0.0, sumX = 0.0;
        for (uint32_t y = 40; y < 56; ++y)
            for (uint32_t x = 0; x < 160; ++x)
                sum += img.at(x, y).a, sumX += x * double(img.at(x, y).a);
        ASSERT_GT(sum, 1.0) << "view " << view << ": the column shows";
        const double got = sumX / sum;
        std::printf("texel place, view %d: column at x %.2f px, the mapping says %.2f\n", view, got,
                    want);
        worst = std::max(worst, std::fabs(got - want));
    }
    EXPECT_LT(worst, 1.0); // pixels; the lock is 103 px across
    gRenderer->setClusters({});
}

namespace {
// A lock 2 long from y = 1 (its start) down to y = −1, radius 0.3, a
// uniform texture, seen head-on: `attributes` sets its fades.
RgbaImage renderFadedLock(const texelgen::FuzzyTexture& uniform,
                          const std::function<void(HairAttributes&)>& attributes) {
    RenderSettings s = smallFrame(96, 96);
    s.drawVolumeBox = false;
    s.shading.densityScale = 0.05f;
    s.background = glm::vec4(0.0f);
    s.camera.eye = {0.0f, 0.0f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 50.0f;
    showUniformLock(uniform, {0, 1, 0}, {0, -1, 0}, attributes);
    return gRenderer->render(s, VolumePlacement::standing(), nullptr);
}
// Mean coverage of the lock's middle columns on the row showing height y.
double fadedLockCoverage(const RgbaImage& img, double y) {
    const double pxPerUnit = 48.0 / std::tan(glm::radians(25.0)) / 3.0;
    const uint32_t row = uint32_t(48.0 - y * pxPerUnit);
    double sum = 0.0;
    for (uint32_t x = 44; x < 52; ++x)
        sum += img.at(x, row).a;
    return sum / 8.0;
}
} // namespace

// Root fade (HairAttributes::rootFade): a lock whose density fades in over
// the first quarter of its length is fainter there than the same lock cut,
// more so nearer its start, and the same past the fade.
TEST_F(Engine, RootFadeThinsTheStartOfALock) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    const RgbaImage cut = renderFadedLock(uniform, [](HairAttributes&) {});
    const RgbaImage faded = renderFadedLock(uniform, [](HairAttributes& a) { a.rootFade = 0.25; });
    (void)writeImage(outDir() + "/root_fade_cut.png", cut);
    (void)writeImage(outDir() + "/root_fade.png", faded);
    auto coverage = fadedLockCoverage;
    // The fade spans y = 1 … 0.5 (a quarter of 2).
    const double near = coverage(faded, 0.92) / coverage(cut, 0.92),
                 mid = coverage(faded, 0.75) / coverage(cut, 0.75),
                 past = coverage(faded, 0.2) / coverage(cut, 0.2);
    std::printf(
        "root fade: faded/cut coverage %.3f at 4%%, %.3f at 12.5%%, %.3f at 40%% of the length\n",
        near, mid, past);
    EXPECT_GT(coverage(cut, 0.92), 0.05); // the cut lock shows there
    EXPECT_LT(near, 0.25);                // smoothstep(0, 0.25, 0.04) ≈ 0.07
    EXPECT_GT(mid, near);
    EXPECT_LT(mid, 0.75);         // smoothstep at ½ of the fade = ½
    EXPECT_NEAR(past, 1.0, 1e-3); // past the fade: the same
    gRenderer->setClusters({});
}

// Tip fade (HairAttributes::tipFade): by default a lock's density fades out
// over the last 15% of its length; at 0 (a fitted scene's: its texture
// holds where its strands end) the lock is as dense at its tip as in its
// middle, and the same as the default away from the tip.
TEST_F(Engine, TipFadeZeroKeepsTheTipOfALock) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    const RgbaImage faded = renderFadedLock(uniform, [](HairAttributes&) {});
    const RgbaImage kept = renderFadedLock(uniform, [](HairAttributes& a) { a.tipFade = 0.0; });
    (void)writeImage(outDir() + "/tip_fade.png", faded);
    (void)writeImage(outDir() + "/tip_fade_none.png", kept);
    auto coverage = fadedLockCoverage;
    // y = −0.92 is 4% of the length from the tip: the default fade there is
    // 1 − smoothstep(0.85, 1, 0.96) ≈ 0.18 of the density.
    const double nearTip = coverage(faded, -0.92) / coverage(kept, -0.92),
                 middle = coverage(faded, 0.0) / coverage(kept, 0.0);
    std::printf("tip fade: default/none coverage %.3f at 4%% from the tip, %.3f mid-length\n",
                nearTip, middle);
    EXPECT_GT(coverage(kept, -0.92), 0.05);
    EXPECT_NEAR(coverage(kept, -0.92), coverage(kept, 0.0), 0.1 * coverage(kept, 0.0));
    EXPECT_LT(nearTip, 0.35);
    EXPECT_NEAR(middle, 1.0, 1e-3);
    gRenderer->setClusters({});
}

// Merged slices (RenderSettings::clusterSliceMerge): one drawn slice samples
// four along each pixel's ray and appends one node. On a stack of known
// densities — a uniform texture, one tangent — the composite is the same as
// four nodes: the same opacity and colour in the lock's interior, with a
// quarter of the drawn slices and fewer fragments and nodes.
TEST_F(Engine, MergedSlicesComposeAsTheSlicesTheyStandFor) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    showUniformLock(uniform, {0, -0.8, 0}, {0, 0.8, 0});
    RenderSettings s = smallFrame(96, 96);
    s.drawVolumeBox = false;
    s.shading.densityScale = 0.2f;
    s.camera.eye = {0.3f, 0.2f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 40.0f;
    s.clusterSlicePixels = 2.0f; // ~14 slices across the lock: groups of four
    FrameStats one, four;
    s.clusterSliceMerge = 1;
    RgbaImage single = gRenderer->render(s, VolumePlacement::standing(), &one);
    s.clusterSliceMerge = 4;
    RgbaImage merged = gRenderer->render(s, VolumePlacement::standing(), &four);
    (void)writeImage(outDir() + "/merged_lock_1.png", single);
    (void)writeImage(outDir() + "/merged_lock_4.png", merged);
    // The interior: pixels where the unmerged lock is nearly opaque's opposite
    // (well inside, away from the silhouette and the tip fades).
    double worst = 0.0;
    int inside = 0;
    for (uint32_t y = 30; y < 66; ++y)
        for (uint32_t x = 40; x < 56; ++x) {
            const auto &a = single.at(x, y), &b = merged.at(x, y);
            worst = std::max({worst, double(std::abs(a.r - b.r)), double(std::abs(a.g - b.g)),
                              double(std::abs(a.b - b.b)), double(std::abs(a.a - b.a))});
            inside += a.a > 0.5f;
        }
    const ImageDiff d = compareImages(merged, single, 0.03);
    std::printf("merged lock: %u vs %u drawn-slice triangles, %llu vs %llu nodes, interior worst "
                "%.4f, rmse %.4f\n",
                unsigned(four.sliceTriangles), unsigned(one.sliceTriangles),
                (unsigned long long)four.nodes, (unsigned long long)one.nodes, worst, d.rmse);
    EXPECT_EQ(inside, 36 * 16);    // the window is inside the lock
    EXPECT_LT(worst, 3.0 / 255.0); // 16-bit alpha and 10-bit tangents in nodes, 8-bit output
    EXPECT_LT(d.rmse, 0.01);       // edges: the drawn slice covers the others to within a pixel
    EXPECT_EQ(one.slices, four.slices);                     // the same samples...
    EXPECT_LE(four.sliceTriangles * 3, one.sliceTriangles); // ...drawn as a quarter of the slices
    EXPECT_LT(four.nodes * 2, one.nodes);
    gRenderer->setClusters({});
}

// tilesAcross: the texture's (s, t) square tiles n times, mirrored, across a
// flattened cluster's wide axis (texture +y). A texture dense only where
// t < ½, on a flat lock seen face-on: once across, one half of the lock
// shows hair; twice, the two outer quarters (t < ¼ and, mirrored, t > ¾) and
// not the middle.
TEST_F(Engine, TilesAcrossMirrorTheTextureAcrossAFlatCluster) {
    texelgen::FuzzyTexture half;
    half.nx = half.ny = half.nz = 16;
    half.density.assign(half.cells(), texelgen::floatToHalf(0.0f));
    half.tangent.assign(half.cells(), {0, 0, 127, 127});
    for (uint32_t z = 0; z < 16; ++z)
        for (uint32_t y = 0; y < 8; ++y)
            for (uint32_t x = 0; x < 16; ++x)
                half.density[half.index(x, y, z)] = texelgen::floatToHalf(0.8f);
    RenderSettings s = smallFrame(128, 128);
    s.drawVolumeBox = false;
    s.camera.eye = {0.0f, 0.0f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 20.0f; // 128 px over 1.06: 121 px a unit
    // The share of hair pixels (any channel 0.1 off the background) in the
    // middle rows over columns whose offset from the lock's axis is a
    // fraction [f0, f1) of its half-width on the side `side` (+1 or −1). The
    // half-width in pixels is measured from the once-across image.
    double halfWidth = 48.0;
    auto isHair = [](const RgbaImage& img, uint32_t x, uint32_t y) {
        const glm::vec4 a = img.at(x, y), bg = img.at(0, 0);
        return std::max({std::abs(a.r - bg.r), std::abs(a.g - bg.g), std::abs(a.b - bg.b)}) > 0.1f;
    };
    auto band = [&](const RgbaImage& img, double f0, double f1, int side) {
        double sum = 0.0;
        int n = 0;
        for (uint32_t y = 48; y < 80; ++y)
            for (int x = 0; x < int(img.width); ++x) {
                double f = side * (x + 0.5 - 64.0) / halfWidth;
                if (f >= f0 && f < f1)
                    sum += isHair(img, uint32_t(x), y), ++n;
            }
        return n ? sum / n : -1.0;
    };
    RgbaImage images[2];
    for (int n = 1; n <= 2; ++n) {
        SceneCluster c;
        c.shape.trajectory = {{0, -0.8, 0}, {0, 0.8, 0}};
        c.shape.rootRadius = c.shape.tipRadius = 0.1;
        c.shape.aspect = 4.0;            // 0.4 wide either side, along x
        c.shape.startNormal = {0, 0, 1}; // thickness towards the eye
        c.attributes.repeatLength = 0.5;
        c.attributes.tilesAcross = n;
        gRenderer->setVolumes({&half});
        gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
        images[n - 1] = gRenderer->render(s, VolumePlacement::standing(), nullptr);
        (void)writeImage(outDir() + "/tiles_across_" + std::to_string(n) + ".png", images[n - 1]);
    }
    gRenderer->setClusters({});
    // Once across: hair on one side of the axis only (which is the frame's);
    // its extent there is the lock's half-width (less the fuzzy edge).
    int first = -1, last = -1;
    for (uint32_t x = 0; x < 128; ++x)
        if (isHair(images[0], x, 64))
            last = int(x), first = first < 0 ? int(x) : first;
    ASSERT_GE(first, 0);
    const bool onLeft = first + last < 128;
    halfWidth = onLeft ? 64.0 - first : last + 1 - 64.0;
    EXPECT_GT(halfWidth, 30.0);
    const double dense1 = band(images[0], 0.15, 0.8, onLeft ? -1 : 1);
    const double empty1 = band(images[0], 0.15, 0.8, onLeft ? 1 : -1);
    std::printf("tiles across 1: half-width %.0f px, dense side %.3f, other %.3f\n", halfWidth,
                dense1, empty1);
    EXPECT_GT(dense1, 0.9);
    EXPECT_LT(empty1, 0.02);
    // Twice: mirrored about the axis, the outer parts dense, the middle empty.
    const double outL = band(images[1], 0.6, 0.85, -1), outR = band(images[1], 0.6, 0.85, 1);
    const double mid = 0.5 * (band(images[1], 0.0, 0.3, -1) + band(images[1], 0.0, 0.3, 1));
    int asymmetric = 0;
    for (uint32_t y = 48; y < 80; ++y)
        for (uint32_t x = 0; x < 64; ++x)
            asymmetric += isHair(images[1], x, y) != isHair(images[1], 127 - x, y);
    std::printf("tiles across 2: outer %.3f / %.3f, middle %.3f, %d columns off mirror\n", outL,
                outR, mid, asymmetric);
    EXPECT_GT(outL, 0.9);
    EXPECT_GT(outR, 0.9);
    EXPECT_LT(mid, 0.02);
    EXPECT_LE(asymmetric, 2 * 32); // a pixel's rounding at each band edge, no more
}

TEST_F(Engine, ClustersTooManyForOneBindingAreRefused) {
    const uint64_t limit = std::min<uint64_t>(gDevice->properties().limits.maxStorageBufferRange,
                                              gDevice->maxAllocation());
    if (limit > (1ull << 30))
        GTEST_SKIP() << "the device binds " << (limit >> 20) << " MiB: too many rings to build";
    // Separate one-stretch clusters: at the coarsest, 4 slices of one quad
    // (6 vertices) each, drawn merged as one (the default four a drawn slice).
    const RenderSettings s = smallFrame(16, 16);
    ASSERT_EQ(s.clusterSliceMerge, 4u);
    const uint64_t perStretch = 1 * 6 * sizeof(gpu::SliceVertex);
    auto clusters = [](uint64_t n) {
        ClusterRings r;
        for (uint64_t i = 0; i < n; ++i) {
            gpu::ClusterRing a{};
            a.origin = glm::vec4(float(i % 100) * 0.01f, float(i / 100) * 0.01f, 0, 0);
            a.normal = glm::vec4(1, 0, 0, 0.005f);
            a.binormal = glm::vec4(0, 1, 0, 1.0f);
            a.params = glm::vec4(0, 16, 0, 0);
            gpu::ClusterRing b = a;
            b.origin.z = -0.01f;
            r.stretchFirstRing.push_back(uint32_t(r.rings.size()));
            r.rings.push_back(a);
            r.rings.push_back(b);
        }
        return r;
    };
    const uint64_t fits = limit / perStretch;
    EXPECT_TRUE(gRenderer->checkClusters(clusters(fits), s));
    Status over = gRenderer->checkClusters(clusters(fits + 1), s);
    ASSERT_FALSE(over);
    EXPECT_NE(over.error().message.find(std::to_string(fits + 1) + " clusters"), std::string::npos)
        << over.error().message;
    EXPECT_NE(over.error().message.find("fewer clusters"), std::string::npos);
}

namespace {

// A straight lock face-on, from y = 1 (its start) to y = −1, in a `size`²
// frame over a transparent background (alpha is its coverage).
RenderSettings faceOnLockFrame(uint32_t size) {
    RenderSettings s = smallFrame(size, size);
    s.drawVolumeBox = false;
    s.background = glm::vec4(0.0f);
    s.shadows = false;
    s.camera.eye = {0.0f, 0.0f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 50.0f;
    return s;
}
// faceOnLockFrame(192)'s pixels a unit at the origin's depth, and the row
// showing height 1 − 2u of a lock from y = 1 to y = −1.
double lockPixelsPerUnit() {
    return 96.0 / std::tan(glm::radians(25.0)) / 3.0;
}
double lockRowOf(double u) {
    return 96.0 - (1.0 - 2.0 * u) * lockPixelsPerUnit();
}

// A lock 2 long from y = 1 (its start) down to y = −1, radius 0.3, a uniform
// texture, seen face-on (faceOnLockFrame(192)); `attributes` sets its fades.
// Across its middle 0.4, each column's row where coverage falls below half
// its mid-length coverage, scanning from u = `from` towards u = `to`:
// returned as the rows' mean and standard deviation, with the image.
struct LockEnd {
    double mean = 0.0, spread = 0.0;
    RgbaImage image;
};
LockEnd lockEnd(double from, double to, const std::function<void(HairAttributes&)>& attributes) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    showUniformLock(uniform, {0, 1, 0}, {0, -1, 0}, [&](HairAttributes& a) {
        a.tiling = HairAttributes::Tiling::kOnce;
        attributes(a);
    });
    RenderSettings s = faceOnLockFrame(192);
    s.shading.densityScale = 0.3f;
    LockEnd out;
    out.image = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    gRenderer->setClusters({});
    const double px = lockPixelsPerUnit();
    const uint32_t mid = uint32_t(lockRowOf(0.5)), last = uint32_t(lockRowOf(to));
    std::vector<double> ends;
    for (uint32_t x = 96 - uint32_t(0.2 * px); x <= 96 + uint32_t(0.2 * px); ++x) {
        const float full = out.image.at(x, mid).a;
        EXPECT_GT(full, 0.3f) << x;
        uint32_t y = uint32_t(lockRowOf(from));
        while (y != last && out.image.at(x, y).a >= 0.5f * full)
            y = to > from ? y + 1 : y - 1;
        ends.push_back(double(y));
    }
    for (double e : ends)
        out.mean += e / double(ends.size());
    for (double e : ends)
        out.spread += (e - out.mean) * (e - out.mean) / double(ends.size());
    out.spread = std::sqrt(out.spread);
    return out;
}
} // namespace

// Ragged tips (shared/cluster_fades.h, raggedFade): a lock's tip fades
// strand by strand — column by column of its cross-section — not as one
// front cut square across it. Across the lock, the rows where coverage
// falls below half spread over several pixels (before, every column ended
// on the same row), centred near where the smooth fade is ½.
TEST_F(Engine, ALocksTipEndsColumnByColumnNotSquare) {
    const LockEnd tip = lockEnd(0.8, 1.0, [](HairAttributes&) {});
    (void)writeImage(outDir() + "/ragged_tip.png", tip.image);
    // Where the smooth fade (1 − smoothstep(0.85, 1, u)) is ½: u = 0.925.
    std::printf("lock tip: columns end at row %.1f ± %.1f (the smooth fade's half at %.1f)\n",
                tip.mean, tip.spread, lockRowOf(0.925));
    EXPECT_GT(tip.spread, 1.5); // ragged, not one row
    // Where the fade says, on average (within 4 px: coverage is not linear
    // in density, so half the coverage lies a little past half the density).
    EXPECT_NEAR(tip.mean, lockRowOf(0.925), 0.06 * lockPixelsPerUnit());
}

// Ragged starts, as the tips: a grown lock's start (rootFade), where the
// thesis's cut cross-section drew a straight-edged block on the crown,
// begins strand by strand. Cut (rootFade 0), every column begins on the
// same row.
TEST_F(Engine, ALocksStartBeginsColumnByColumnNotSquare) {
    const LockEnd faded = lockEnd(0.3, 0.0, [](HairAttributes& a) { a.rootFade = 0.2f; });
    const LockEnd cut = lockEnd(0.3, 0.0, [](HairAttributes& a) { a.rootFade = 0.0f; });
    (void)writeImage(outDir() + "/ragged_start.png", faded.image);
    (void)writeImage(outDir() + "/cut_start.png", cut.image);
    // smoothstep(0, 0.2, u) is ½ at u = 0.1.
    std::printf("lock start: columns begin at row %.1f ± %.1f (the fade from row %.1f to %.1f); "
                "cut, at %.1f ± %.1f\n",
                faded.mean, faded.spread, lockRowOf(0.0), lockRowOf(0.2), cut.mean, cut.spread);
    EXPECT_GT(faded.spread, 1.5);
    EXPECT_LT(cut.spread, 0.75);
    // Within the fade, nearer its start than its half: coverage saturates,
    // so half the coverage comes before half the density.
    EXPECT_GT(faded.mean, lockRowOf(0.025));
    EXPECT_LT(faded.mean, lockRowOf(0.1) + 1.0);
}

// Where one lock lies over another (a cluster overlap), the upper lock's
// side ends over a few pixels (its fuzzy, ragged edge), not as a straight
// cut: a vertical lock in front of a horizontal one, lit along the
// horizontal, so that the lower lock is dark (its tangent along the light)
// and the upper bright. Averaged down the upper lock's edge, no step between
// neighbouring columns is more than a third of the two locks' contrast
// (measured: 0.23 of 0.72). The fades act on density, so a lock far denser
// than a baked texture's (densityScale 2 here) saturates before its fade
// and still ends in one step (0.68 of 0.79).
TEST_F(Engine, ALockOverAnotherEndsAtASoftEdge) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    SceneCluster upper, lower;
    upper.shape.trajectory = {{0, 1, 0.4}, {0, -1, 0.4}};
    lower.shape.trajectory = {{-1, 0, 0}, {1, 0, 0}};
    for (SceneCluster* c : {&upper, &lower}) {
        c->shape.rootRadius = c->shape.tipRadius = 0.3;
        c->attributes.tiling = HairAttributes::Tiling::kOnce;
    }
    gRenderer->setVolumes({&uniform});
    gRenderer->setClusters(buildClusterRings({upper, lower}, {0u, 0u}, 16u));
    RenderSettings s = faceOnLockFrame(192);
    s.shading.densityScale = 0.3f;
    s.shading.ks = 0.0f;
    s.lights = {Light{false, {1, 0, 0.2f}, {1, 1, 1}}};
    const RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    gRenderer->setClusters({});
    (void)writeImage(outDir() + "/lock_over_lock.png", img);
    // The upper lock spans x in ±0.3 at depth 0.4, a little wider on screen
    // (nearer the eye); the profile runs across its right edge over the
    // lower lock, in rows within ±0.15 of y = 0.
    const double px = lockPixelsPerUnit();
    auto lum = [&](uint32_t x, uint32_t y) {
        const glm::vec4 p = img.at(x, y);
        return double(p.r + p.g + p.b);
    };
    std::vector<double> profile;
    const uint32_t x0 = uint32_t(96.0 + 0.1 * px), x1 = uint32_t(96.0 + 0.6 * px);
    for (uint32_t x = x0; x <= x1; ++x) {
        double sum = 0.0;
        int n = 0;
        for (uint32_t y = uint32_t(96.0 - 0.15 * px); y <= uint32_t(96.0 + 0.15 * px); ++y)
            sum += lum(x, y), ++n;
        profile.push_back(sum / n);
    }
    const double upperLum = profile.front(), lowerLum = profile.back();
    double step = 0.0;
    for (size_t i = 1; i < profile.size(); ++i)
        step = std::max(step, std::fabs(profile[i] - profile[i - 1]));
    std::printf("lock over lock: upper %.3f, lower %.3f, largest step between columns %.3f\n",
                upperLum, lowerLum, step);
    ASSERT_GT(upperLum - lowerLum, 0.1); // the two locks differ
    EXPECT_LT(step, (upperLum - lowerLum) / 3.0);
}

// Tile seams (hair_append.frag, filteredTangent): a lock whose texture
// slants its strands 35° across it, tiled mirrored, flips that slant at
// every seam; lit so that one slant catches the highlight and the other
// does not, the seams drew straight lines across the lock. Down its middle
// the shading now changes over a few rows at each seam: no jump between
// neighbouring rows is more than a third of the tiles' contrast.
TEST_F(Engine, ATileSeamDrawsNoStraightLineAcrossALock) {
    texelgen::FuzzyTexture slanted = uniformTexture();
    slanted.tangent.assign(slanted.cells(), {36, 0, 52, 127}); // 35° off the axis, over 0.6 / 0.5
    SceneCluster c;
    c.shape.trajectory = {{0, 1, 0}, {0, -1, 0}};
    c.shape.rootRadius = c.shape.tipRadius = 0.3;
    c.attributes.repeatLength = 0.5; // seams at y = 0.5, 0, −0.5
    c.attributes.tiling = HairAttributes::Tiling::kMirror;
    gRenderer->setVolumes({&slanted});
    gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
    RenderSettings s = faceOnLockFrame(192);
    s.shading.densityScale = 1.0f;
    s.shading.ks = 1.0f;
    s.shading.exponent = 40.0f;
    s.lights = {Light{false, {0.82f, 0.57f, 1.0f}, {1, 1, 1}},
                Light{false, {-0.82f, 0.57f, 1.0f}, {0, 0, 0}}};
    const RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    (void)writeImage(outDir() + "/tile_seams.png", img);
    const double px = 96.0 / std::tan(glm::radians(25.0)) / 3.0;
    // The lock's middle column, from u = 0.05 to 0.8 (past the start, before the tip).
    std::vector<double> lum;
    for (uint32_t y = uint32_t(96.0 - 0.9 * px); y <= uint32_t(96.0 + 0.6 * px); ++y) {
        const glm::vec4 p = img.at(96, y);
        lum.push_back(double(p.r + p.g + p.b) / 3.0);
    }
    const double contrast =
        *std::max_element(lum.begin(), lum.end()) - *std::min_element(lum.begin(), lum.end());
    double jump = 0.0;
    for (size_t i = 1; i < lum.size(); ++i)
        jump = std::max(jump, std::fabs(lum[i] - lum[i - 1]));
    std::printf("tile seams: contrast between the tiles %.3f, largest jump between rows %.3f\n",
                contrast, jump);
    EXPECT_GT(contrast, 0.15); // the tiles do differ
    EXPECT_LT(jump, contrast / 3.0);
    gRenderer->setClusters({});
}

// The filtered tangent (hair_append.frag, filteredTangent): where a texel's
// directions agree (|tangent| = 1, full coherence) a lock shades with the
// texel's own direction; where they disagree (a short tangent) the length it
// lacks is made up along the axis, so it shades nearer the axis. A lock,
// its texture's strands 80° off the axis (x 0.985, z 0.174; the lock 0.6
// wide and 2 long, so 59.5° in the world where the texture's x runs
// radially), lit along the axis: Kajiya–Kay's diffuse is the sine of the
// tangent's angle to the axis, computed here from the texel on its own.
// Seen along the contour's binormal, the same texels run round the contour
// there, and the mapping shortens their slant to π/4 (diskTangent).
TEST_F(Engine, TheTangentTurnsTowardsTheAxisWhereTexelsDisagree) {
    SceneCluster c;
    c.shape.trajectory = {{0, 1, 0}, {0, -1, 0}};
    c.shape.rootRadius = c.shape.tipRadius = 0.3;
    c.attributes.tiling = HairAttributes::Tiling::kOnce;
    const Frame f = GeneralizedCylinder(c.shape).frameAt(0.5);
    // Seen along `axis` (the contour's normal or binormal), the middle
    // column's rays cross the cross-section along that diameter.
    auto shade = [&](float coherence, glm::dvec3 axis) {
        texelgen::FuzzyTexture t = uniformTexture();
        const int8_t tx = int8_t(std::lround(127.0 * 0.985 * coherence)),
                     tz = int8_t(std::lround(127.0 * 0.174 * coherence));
        t.tangent.assign(t.cells(), {tx, 0, tz, 127});
        gRenderer->setVolumes({&t});
        gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
        RenderSettings s = faceOnLockFrame(96);
        s.camera.eye = glm::vec3(3.0 * axis);
        s.camera.fovYDegrees = 8.0f; // nearly parallel rays: one diameter
        s.shading = Shading{};
        s.shading.hairColor = glm::vec3(1.0f);
        s.shading.ambient = 0.0f, s.shading.kd = 1.0f, s.shading.ks = 0.0f;
        s.shading.densityScale = 2.0f;
        s.lights = {Light{false, {0, 1, 0}, {1, 1, 1}}};
        const RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), nullptr);
        double sum = 0.0;
        size_t n = 0;
        for (uint32_t y = 20; y < 76; ++y) // the lock's middle, away from its ends
            for (uint32_t x = 46; x < 50; ++x)
                if (const glm::vec4 p = img.at(x, y); p.a > 0.9f)
                    sum += double(p.g / p.a), ++n;
        EXPECT_GT(n, 100u) << coherence;
        return sum / double(std::max<size_t>(n, 1));
    };
    // The expected diffuse: the texel's direction (x, z), made up along the
    // axis by 1 − coherence, through the lock's proportions (x × 0.6, z × 2),
    // and through the cross-section's mapping (shared/cluster_mapping.h): on
    // the normal's diameter a step in s is radial and keeps its length, on
    // the binormal's it runs along the contour, π/4 as long.
    auto expected = [](double coherence, double alongS) {
        const double x = 0.985 * coherence, z = 0.174 * coherence + (1.0 - coherence);
        return std::sin(std::atan2(x * alongS * 0.6, z * 2.0));
    };
    const double quarter = 3.14159265358979 / 4.0;
    const double agree = shade(1.0f, f.normal), disagree = shade(0.2f, f.normal),
                 agreeB = shade(1.0f, f.binormal);
    std::printf("diffuse lit along the axis: coherent texels %.3f (expected %.3f), incoherent "
                "%.3f (expected %.3f; unfiltered it would be %.3f); seen along the binormal "
                "%.3f (expected %.3f)\n",
                agree, expected(1.0, 1.0), disagree, expected(0.2, 1.0), expected(1.0, 1.0), agreeB,
                expected(1.0, quarter));
    EXPECT_NEAR(agree, expected(1.0, 1.0), 0.03);
    EXPECT_NEAR(disagree, expected(0.2, 1.0), 0.03);
    EXPECT_LT(disagree, 0.5 * agree);
    EXPECT_NEAR(agreeB, expected(1.0, quarter), 0.03);
    gRenderer->setClusters({});
}

// One highlight band that moves with the light as the model says: a lock
// bent into a half circle of radius 0.8 in the image plane (its tangent at
// arc angle θ is (−sin θ, cos θ)), seen face-on (the eye ⟂ every tangent),
// coherent texture along it. Kajiya–Kay's highlight peaks where the tangent
// is perpendicular to the light, θ = φ for a light at angle φ in the plane;
// the R lobe (model "lobes") peaks where asin(t·l) = α = −7°: its directions
// lean towards the root (Marschner et al.'s cuticle tilt), which on a bent
// lock puts the band about 7.3° further towards the tip (θ = 180°), as
// Marschner et al. and Scheuermann's real-time version show the primary
// highlight.
namespace {
// The lock of the highlight-band tests: a half circle of radius 0.8 in the
// image plane from its root at arc angle 0 to its tip at 180°, coherent
// texture along it, drawn lit from arc angle φ (and 0.3 towards the eye).
void showBentLock(const texelgen::FuzzyTexture& uniform, HairAttributes::Tiling tiling) {
    SceneCluster c;
    for (int k = 0; k <= 12; ++k) {
        const double th = glm::radians(15.0 * k);
        c.shape.trajectory.push_back({0.8 * std::cos(th), 0.8 * std::sin(th) - 0.3, 0.0});
    }
    c.shape.rootRadius = c.shape.tipRadius = 0.05;
    c.attributes.tiling = tiling;
    c.attributes.repeatLength = 0.2; // about 14° of arc a tile, where it tiles
    gRenderer->setVolumes({&uniform});
    gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
}
RgbaImage renderBentLock(double phiDegrees, Shading::Model model, float ks = 1.0f,
                         float lightSpecular = 1.0f) {
    RenderSettings s = faceOnLockFrame(160);
    s.shading = Shading{};
    s.shading.model = model;
    s.shading.hairColor = glm::vec3(0.3f);
    s.shading.ks = ks;
    s.shading.exponent = 80.0f;
    s.shading.densityScale = 2.0f;
    const double phi = glm::radians(phiDegrees);
    s.lights = {Light{false, {float(std::cos(phi)), float(std::sin(phi)), 0.3f}, {1, 1, 1}}};
    s.lights[0].specular = lightSpecular;
    return gRenderer->render(s, VolumePlacement::standing(), nullptr);
}
// The largest difference of two images' channels.
float largestDifference(const RgbaImage& a, const RgbaImage& b) {
    float worst = 0.0f;
    for (uint32_t y = 0; y < a.height; ++y)
        for (uint32_t x = 0; x < a.width; ++x) {
            const glm::vec4 d = glm::abs(a.at(x, y) - b.at(x, y));
            worst = std::max({worst, d.r, d.g, d.b, d.a});
        }
    return worst;
}
} // namespace

TEST_F(Engine, ABentLockShowsOneHighlightBandThatFollowsTheLight) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    showBentLock(uniform, HairAttributes::Tiling::kOnce);
    auto peak = [&](double phiDegrees, Shading::Model model) {
        const RgbaImage img = renderBentLock(phiDegrees, model);
        (void)writeImage(outDir() + "/highlight_band_" + std::to_string(int(phiDegrees)) +
                             (model == Shading::Model::kLobes ? "_lobes" : "") + ".png",
                         img);
        const double px = 80.0 / std::tan(glm::radians(25.0)) / 3.0;
        double best = -1.0, bestTheta = 0.0;
        for (double deg = 15.0; deg <= 150.0; deg += 0.5) {
            const double th = glm::radians(deg);
            const glm::vec4 p = img.at(uint32_t(80.0 + 0.8 * std::cos(th) * px),
                                       uint32_t(80.0 - (0.8 * std::sin(th) - 0.3) * px));
            const double lum = double(p.r + p.g + p.b);
            if (lum > best)
                best = lum, bestTheta = deg;
        }
        return bestTheta;
    };
    for (double phi : {50.0, 100.0}) {
        const double kk = peak(phi, Shading::Model::kKajiyaKay),
                     lobes = peak(phi, Shading::Model::kLobes);
        std::printf("light at %.0f°: Kajiya–Kay highlight at %.1f°, R lobe at %.1f°\n", phi, kk,
                    lobes);
        EXPECT_NEAR(kk, phi, 4.0);
        EXPECT_NEAR(lobes - kk, 7.3, 3.0); // towards the tip
    }
    gRenderer->setClusters({});
}

// A light's specular (Light::specular) scales its highlights as Ks does and
// nothing else, in both models: the lock lit by a light of specular k is the
// lock whose Ks is k times as large, and the highlight shows at all.
TEST_F(Engine, ALightsSpecularScalesItsHighlightsAsKsDoes) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    showBentLock(uniform, HairAttributes::Tiling::kOnce);
    for (Shading::Model model : {Shading::Model::kKajiyaKay, Shading::Model::kLobes}) {
        const RgbaImage full = renderBentLock(50.0, model, 0.8f, 1.0f);
        const RgbaImage none = renderBentLock(50.0, model, 0.8f, 0.0f);
        const RgbaImage half = renderBentLock(50.0, model, 0.8f, 0.5f);
        const float offNone = largestDifference(none, renderBentLock(50.0, model, 0.0f, 1.0f)),
                    offHalf = largestDifference(half, renderBentLock(50.0, model, 0.4f, 1.0f)),
                    highlight = largestDifference(full, none);
        std::printf("light specular, %s: highlight up to %.3f; specular 0 against Ks 0 off by "
                    "%.5f, 0.5 against Ks/2 by %.5f\n",
                    model == Shading::Model::kLobes ? "lobes" : "Kajiya-Kay", highlight, offNone,
                    offHalf);
        EXPECT_GT(highlight, 0.2f);
        EXPECT_LT(offNone, 1e-4f);
        EXPECT_LT(offHalf, 1e-4f);
    }
    gRenderer->setClusters({});
}

// Mirrored tiles (the default tiling) run the texture's height backwards;
// their strands, walked from the root, still point to the tip, so the lobes
// model's band, which leans tipwards, lies where it does untiled. The
// uniform texture is the same hair in every tile, so the image must be too:
// a tangent pointed tip to root in every other tile moved the band there by
// twice the cuticle tilt, and ended it at the tile's edge.
TEST_F(Engine, MirroredTilesKeepTheLobesHighlightWhereItIs) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    showBentLock(uniform, HairAttributes::Tiling::kOnce);
    const RgbaImage once = renderBentLock(50.0, Shading::Model::kLobes);
    showBentLock(uniform, HairAttributes::Tiling::kMirror);
    const RgbaImage mirrored = renderBentLock(50.0, Shading::Model::kLobes);
    (void)writeImage(outDir() + "/highlight_once.png", once);
    (void)writeImage(outDir() + "/highlight_mirrored.png", mirrored);
    // The lock's ends are left out: untiled, its first and last texels
    // blend with the atlas's zero padding, where tiles clamp to their texel
    // centres, so the two differ there by design.
    const double px = 80.0 / std::tan(glm::radians(25.0)) / 3.0, endX = 0.8 * px,
                 endY = 80.0 + 0.3 * px;
    double brightest = 0.0;
    uint32_t lock = 0, differ = 0;
    for (uint32_t y = 0; y < once.height; ++y)
        for (uint32_t x = 0; x < once.width; ++x) {
            if (std::fabs(y + 0.5 - endY) < 8.0 &&
                std::fabs(std::fabs(x + 0.5 - 80.0) - endX) < 8.0)
                continue;
            const glm::vec4 a = once.at(x, y), b = mirrored.at(x, y);
            brightest = std::max(brightest, double(a.r + a.g + a.b));
            lock += a.a > 0.1f;
            const float d =
                std::max({std::fabs(a.r - b.r), std::fabs(a.g - b.g), std::fabs(a.b - b.b)});
            differ += d > 0.01f;
        }
    std::printf("lobes band, mirrored tiles against none: %u of the lock's %u pixels differ by "
                "over 0.01 (brightest %.3f)\n",
                differ, lock, brightest);
    EXPECT_GT(brightest, 1.0); // the band shows
    EXPECT_GT(lock, 600u);
    EXPECT_EQ(differ, 0u);
    gRenderer->setClusters({});
}
