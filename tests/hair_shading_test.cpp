#include "common/rng.h"
#include "shared/kajiya_kay.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;

namespace {
// A straight strand along +y lit and seen in the x-y plane: the response's
// longitudinal angles are then exactly the given ones.
glm::vec3 dirAt(double thetaDegrees, double side) {
    double th = glm::radians(thetaDegrees);
    return glm::vec3(float(side * std::cos(th)), float(std::sin(th)), 0.0f);
}
} // namespace

// The lobes put their highlights where the equations say: R at
// θl + θe = α, TRT at −1.5α; TT only for light from behind; Kajiya–Kay is
// the model-0 case exactly.
TEST(HairLobes, HighlightsWhereTheShiftsPutThem) {
    const glm::vec3 t(0, 1, 0);
    const glm::vec3 white(1.0f);
    const float alpha = glm::radians(-7.0f), beta = glm::radians(5.0f);
    // R only: no diffuse, no TRT weight beyond 0.6·Ks (albedo 0 removes it).
    gpu::vec4 sh(0.0f, 0.0f, 1.0f, 40.0f), lobes(1.0f, alpha, beta, 0.0f);
    const double thetaL = 30.0;
    double bestR = -1e9, bestRAt = 0, bestTRT = -1e9, bestTRTAt = 0;
    for (double te = -89.0; te <= 89.0; te += 0.05) {
        glm::vec3 l = dirAt(thetaL, 1.0), e = dirAt(te, 1.0); // same side: φ = 0
        float r = gpu::hairResponse(t, l, e, glm::vec3(0.0f), sh, lobes).x;
        float trt = gpu::hairResponse(t, l, e, white, sh, lobes).x - r;
        if (r > bestR)
            bestR = r, bestRAt = te;
        if (trt > bestTRT)
            bestTRT = trt, bestTRTAt = te;
    }
    EXPECT_NEAR(bestRAt, glm::degrees(alpha) - thetaL, 0.1);
    EXPECT_NEAR(bestTRTAt, -1.5 * glm::degrees(alpha) - thetaL, 0.1);
    EXPECT_NEAR(bestR, 1.0, 1e-4);   // Ks · M(0) · cos(0)
    EXPECT_NEAR(bestTRT, 0.6, 1e-3); // 0.6·Ks, tinted by albedo 1
    // TT: light from behind (φ = π) transmits, from the eye's side it does not.
    gpu::vec4 tt(1.0f, alpha, beta, 1.0f), none(0.0f, 0.0f, 0.0f, 0.0f);
    glm::vec3 l = dirAt(20.0, -1.0);
    float behind = gpu::hairResponse(t, l, dirAt(-20.0 + 3.5, 1.0), white, none, tt).x;
    float front =
        gpu::hairResponse(t, dirAt(20.0, 1.0), dirAt(-20.0 + 3.5, 1.0), white, none, tt).x;
    EXPECT_GT(behind, 0.9f);
    EXPECT_LT(front, 1e-4f);
    // Model 0 is Kajiya–Kay.
    glm::vec3 a(0.3f, 0.2f, 0.1f);
    gpu::vec4 kk(0.1f, 0.7f, 0.3f, 40.0f);
    glm::vec3 l2 = glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f)),
              e2 = glm::normalize(glm::vec3(-0.2f, 0.1f, 1.0f));
    glm::vec2 ds = gpu::kajiyaKay(t, l2, e2, 0.7f, 0.3f, 40.0f);
    glm::vec3 want = a * ds.x + glm::vec3(ds.y);
    glm::vec3 got = gpu::hairResponse(t, l2, e2, a, kk, gpu::vec4(0.0f));
    EXPECT_NEAR(glm::length(got - want), 0.0f, 1e-6f);
}

// Energy: with albedo 1 and a unit light nothing exceeds the sum of the
// lobes' peaks, Kd + Ks + 0.6·Ks + tt.
TEST(HairLobes, BoundedByTheLobesPeaks) {
    gpu::vec4 sh(0.0f, 0.8f, 0.5f, 40.0f),
        lobes(1.0f, glm::radians(-7.0f), glm::radians(8.0f), 0.7f);
    const float bound = 0.8f + 0.5f + 0.3f + 0.7f;
    Pcg32 rng(3, 4);
    auto unit = [&] {
        glm::vec3 v(float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)),
                    float(rng.uniform(-1, 1)));
        return glm::normalize(v);
    };
    for (int i = 0; i < 20000; ++i) {
        glm::vec3 r = gpu::hairResponse(unit(), unit(), unit(), glm::vec3(1.0f), sh, lobes);
        ASSERT_LE(r.x, bound + 1e-5f);
        ASSERT_GE(r.x, 0.0f);
    }
}

// Where the texture's directions spread (low coherence) the lobes widen:
// the same R peak, spread over more angles.
TEST(HairLobes, WidenWhereDirectionsSpread) {
    const gpu::vec4 lobes(1.0f, glm::radians(-7.0f), glm::radians(6.0f), 0.0f);
    EXPECT_EQ(gpu::coherentLobes(lobes, 1.0f).z, lobes.z);
    EXPECT_NEAR(gpu::coherentLobes(lobes, 0.0f).z, 3.0f * lobes.z, 1e-7f);
    const glm::vec3 t(0, 1, 0), l = dirAt(30.0, 1.0), e = dirAt(-30.0 - 7.0 + 12.0, 1.0);
    const gpu::vec4 sh(0.0f, 0.0f, 1.0f, 40.0f);
    // 12° off the peak: a narrow lobe has almost nothing there, a wide one much more.
    float narrow =
        gpu::hairResponse(t, l, e, glm::vec3(0.0f), sh, gpu::coherentLobes(lobes, 1.0f)).x;
    float wide = gpu::hairResponse(t, l, e, glm::vec3(0.0f), sh, gpu::coherentLobes(lobes, 0.0f)).x;
    EXPECT_LT(narrow, 0.2f);
    EXPECT_GT(wide, 0.7f);
}

// Kajiya–Kay over spread directions (spreadKajiyaKay) against the mean of
// the highlights of the directions themselves: 4 000 tangents spread about
// +y by a Gaussian angle (σ 12°), their coherence from their own tensor as
// the bake computes it (λ1/trace mapped to 0 … 1), σ² from it. Over a sweep
// of eye directions across the highlight, the mean highlight and the
// widened one of the principal direction hold the same energy and the same
// peak (0.97 and 1.00 of it, measured); the principal direction's own
// highlight (what shading did before) peaks over three times too high.
// coherentShading widens by VKH_SPREAD_SEEN of that spread.
TEST(HairShading, KajiyaKayWidensWhereDirectionsSpreadAsTheirMeanHighlightDoes) {
    Pcg32 rng(11, 2);
    const double sigma = glm::radians(12.0);
    std::vector<glm::vec3> ts;
    double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
    for (int i = 0; i < 4000; ++i) {
        // Box–Muller: two Gaussian tilts away from +y.
        const double r = std::sqrt(-2.0 * std::log(1.0 - rng.uniform())),
                     a = 6.2831853 * rng.uniform();
        const double tx = sigma * r * std::cos(a), tz = sigma * r * std::sin(a);
        const glm::vec3 t =
            glm::normalize(glm::vec3(float(std::tan(tx)), 1.0f, float(std::tan(tz))));
        ts.push_back(t);
        xx += t.x * t.x, yy += t.y * t.y, zz += t.z * t.z, xy += t.x * t.y, xz += t.x * t.z,
            yz += t.y * t.z;
    }
    // +y is the principal direction by symmetry; its eigenvalue share is yy
    // over the trace (the off-diagonal terms vanish on average).
    const double lambdaShare = yy / (xx + yy + zz);
    const float c = float(std::clamp((lambdaShare - 1.0 / 3.0) * 1.5, 0.0, 1.0));
    EXPECT_GT(c, 0.8f);
    EXPECT_LT(c, 0.95f);
    const gpu::vec4 sh(0.0f, 0.0f, 1.0f, 60.0f), kk(0.0f);
    const gpu::vec4 wide = gpu::spreadKajiyaKay(sh, (1.0f - c) / 3.0f);
    EXPECT_EQ(gpu::coherentShading(sh, kk, 1.0f), sh); // coherent: unchanged
    const gpu::vec4 seen = gpu::coherentShading(sh, kk, c);
    EXPECT_NEAR(seen.w, gpu::spreadKajiyaKay(sh, VKH_SPREAD_SEEN * (1.0f - c) / 3.0f).w, 1e-4f);
    EXPECT_LT(seen.w, sh.w);
    EXPECT_GT(seen.w, wide.w);
    EXPECT_EQ(gpu::coherentShading(sh, gpu::vec4(1.0f, -0.1f, 0.1f, 0.0f), c), sh); // lobes
    const glm::vec3 l = dirAt(30.0, 1.0), t(0, 1, 0);
    double meanSum = 0, wideSum = 0, sharpSum = 0, meanPeak = 0, widePeak = 0, sharpPeak = 0;
    for (double th = -70.0; th <= 10.0; th += 0.5) {
        const glm::vec3 e = dirAt(th, 1.0);
        double mean = 0.0;
        for (const glm::vec3& d : ts)
            mean += gpu::kajiyaKay(d, l, e, 0.0f, 1.0f, sh.w).y;
        mean /= double(ts.size());
        const double w = gpu::kajiyaKay(t, l, e, 0.0f, wide.z, wide.w).y;
        const double s = gpu::kajiyaKay(t, l, e, 0.0f, sh.z, sh.w).y;
        meanSum += mean, wideSum += w, sharpSum += s;
        meanPeak = std::max(meanPeak, mean), widePeak = std::max(widePeak, w);
        sharpPeak = std::max(sharpPeak, s);
    }
    EXPECT_NEAR(wideSum / meanSum, 1.0, 0.06);
    EXPECT_NEAR(widePeak / meanPeak, 1.0, 0.06);
    EXPECT_GT(sharpPeak / meanPeak, 2.0);
}
