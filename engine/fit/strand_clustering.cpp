#include "engine/fit/strand_clustering.h"

#include "common/parallel.h"
#include "common/rng.h"
#include "texelgen/baker.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace vkh::fit {

StrandShapes resampleStrands(const StrandModel& model, int samples) {
    StrandShapes out;
    out.samples = std::max(2, samples);
    out.points.reserve(model.strands() * size_t(out.samples));
    out.lengths.reserve(model.strands());
    size_t first = 0;
    std::vector<double> arc;
    for (uint32_t n : model.counts) {
        const glm::vec3* p = model.points.data() + first;
        first += n;
        arc.assign(1, 0.0);
        for (uint32_t k = 1; k < n; ++k)
            arc.push_back(arc.back() + glm::length(glm::dvec3(p[k]) - glm::dvec3(p[k - 1])));
        const double len = arc.back();
        out.lengths.push_back(len);
        size_t seg = 0;
        for (int j = 0; j < out.samples; ++j) {
            const double s = len * j / (out.samples - 1);
            while (seg + 2 < arc.size() && arc[seg + 1] < s)
                ++seg;
            if (n < 2 || len <= 0.0) {
                out.points.push_back(glm::dvec3(p[0]));
                continue;
            }
            const double d = arc[seg + 1] - arc[seg];
            const double t = d > 0.0 ? std::clamp((s - arc[seg]) / d, 0.0, 1.0) : 0.0;
            out.points.push_back(glm::mix(glm::dvec3(p[seg]), glm::dvec3(p[seg + 1]), t));
        }
    }
    return out;
}

namespace {

// A strand's feature vector: its samples, the root weighted (float: half the
// memory traffic of the distance loop, which is the whole cost).
std::vector<float> features(const StrandShapes& s, double rootWeight, size_t& dim) {
    dim = size_t(s.samples + 1) * 3;
    std::vector<float> f(s.strands() * dim);
    const double w = std::sqrt(std::max(0.0, rootWeight - 1.0)); // the root is already once
    for (size_t i = 0; i < s.strands(); ++i) {
        const glm::dvec3* p = s.strand(i);
        float* o = f.data() + i * dim;
        for (int k = 0; k < s.samples; ++k)
            for (int a = 0; a < 3; ++a)
                *o++ = float(p[k][a]);
        for (int a = 0; a < 3; ++a)
            *o++ = float(w * p[0][a]);
    }
    return f;
}

double distance2(const float* a, const float* b, size_t dim) {
    double d = 0.0;
    for (size_t k = 0; k < dim; ++k) {
        const double x = double(a[k]) - double(b[k]);
        d += x * x;
    }
    return d;
}

} // namespace

double lockSpread(const StrandShapes& shapes, const std::vector<uint32_t>& strands) {
    if (strands.size() < 2)
        return 0.0;
    const int m = shapes.samples;
    std::vector<glm::dvec3> mean(size_t(m), glm::dvec3(0.0));
    for (uint32_t s : strands)
        for (int k = 0; k < m; ++k)
            mean[size_t(k)] += shapes.strand(s)[k];
    for (glm::dvec3& p : mean)
        p /= double(strands.size());
    double sum = 0.0;
    for (uint32_t s : strands)
        for (int k = 0; k < m; ++k) {
            const glm::dvec3 d = shapes.strand(s)[k] - mean[size_t(k)];
            sum += glm::dot(d, d);
        }
    return std::sqrt(sum / double(strands.size() * size_t(m)));
}

namespace {

// Splits a lock in two: 2-means seeded by the strand farthest from the
// lock's mean and the one farthest from that (no randomness), Lloyd
// iterations until no strand moves (at most 30). Empty when the lock's
// strands all coincide.
std::pair<std::vector<uint32_t>, std::vector<uint32_t>>
splitLock(const std::vector<float>& f, size_t dim, const std::vector<uint32_t>& lock) {
    auto feature = [&](uint32_t i) { return f.data() + size_t(i) * dim; };
    std::vector<double> mean(dim, 0.0);
    for (uint32_t s : lock)
        for (size_t a = 0; a < dim; ++a)
            mean[a] += feature(s)[a];
    std::vector<float> centre(dim);
    for (size_t a = 0; a < dim; ++a)
        centre[a] = float(mean[a] / double(lock.size()));
    auto farthestFrom = [&](const float* c) {
        uint32_t far = lock[0];
        double d = -1.0;
        for (uint32_t s : lock)
            if (const double e = distance2(feature(s), c, dim); e > d)
                d = e, far = s;
        return far;
    };
    const uint32_t a0 = farthestFrom(centre.data());
    const uint32_t b0 = farthestFrom(feature(a0));
    std::vector<float> ca(feature(a0), feature(a0) + dim), cb(feature(b0), feature(b0) + dim);
    if (distance2(ca.data(), cb.data(), dim) <= 0.0)
        return {};
    std::vector<uint8_t> side(lock.size(), 2);
    for (int it = 0; it < 30; ++it) {
        bool moved = false;
        std::vector<double> sa(dim, 0.0), sb(dim, 0.0);
        size_t na = 0, nb = 0;
        for (size_t i = 0; i < lock.size(); ++i) {
            const float* x = feature(lock[i]);
            const uint8_t s = distance2(x, cb.data(), dim) < distance2(x, ca.data(), dim) ? 1 : 0;
            moved |= s != side[i];
            side[i] = s;
            std::vector<double>& sum = s ? sb : sa;
            (s ? nb : na)++;
            for (size_t a = 0; a < dim; ++a)
                sum[a] += x[a];
        }
        if (!moved || na == 0 || nb == 0)
            break;
        for (size_t a = 0; a < dim; ++a)
            ca[a] = float(sa[a] / double(na)), cb[a] = float(sb[a] / double(nb));
    }
    std::pair<std::vector<uint32_t>, std::vector<uint32_t>> out;
    for (size_t i = 0; i < lock.size(); ++i)
        (side[i] ? out.second : out.first).push_back(lock[i]);
    if (out.first.empty() || out.second.empty())
        return {};
    return out;
}

Clustering splitToSpread(const StrandShapes& shapes, const ClusteringOptions& options) {
    const size_t n = shapes.strands();
    size_t dim = 0;
    const std::vector<float> f = features(shapes, options.rootWeight, dim);
    std::vector<std::vector<uint32_t>> locks(1);
    for (size_t i = 0; i < n; ++i)
        locks[0].push_back(uint32_t(i));
    std::vector<double> spread{lockSpread(shapes, locks[0])};
    const size_t most = std::max<uint32_t>(1, options.clusters);
    Clustering out;
    // The widest lock first (the lowest index among equals), until every
    // lock is within the bound, the most locks are made, or none can split.
    while (locks.size() < most) {
        size_t widest = 0;
        for (size_t l = 1; l < locks.size(); ++l)
            if (spread[l] > spread[widest])
                widest = l;
        if (!(spread[widest] > options.maxSpread))
            break;
        auto [a, b] = splitLock(f, dim, locks[widest]);
        if (a.empty()) {
            spread[widest] = 0.0; // coincident strands: nothing to split
            continue;
        }
        ++out.iterations;
        spread[widest] = lockSpread(shapes, a);
        spread.push_back(lockSpread(shapes, b));
        locks[widest] = std::move(a);
        locks.push_back(std::move(b));
    }
    out.converged = *std::max_element(spread.begin(), spread.end()) <= options.maxSpread;
    // Numbered in order of their first strand, as the k-means groups are.
    std::sort(locks.begin(), locks.end(),
              [](const auto& x, const auto& y) { return x.front() < y.front(); });
    out.assignment.assign(n, 0);
    for (size_t l = 0; l < locks.size(); ++l)
        for (uint32_t s : locks[l])
            out.assignment[s] = uint32_t(l);
    out.groups = uint32_t(locks.size());
    return out;
}

} // namespace

Clustering clusterStrands(const StrandShapes& shapes, const ClusteringOptions& options) {
    Clustering out;
    const size_t n = shapes.strands();
    if (n == 0)
        return out;
    if (options.maxSpread > 0.0)
        return splitToSpread(shapes, options);
    const uint32_t k = uint32_t(std::min<size_t>(std::max<uint32_t>(1, options.clusters), n));
    const int threads = texelgen::resolveThreads(options.threads);
    size_t dim = 0;
    const std::vector<float> f = features(shapes, options.rootWeight, dim);
    auto feature = [&](size_t i) { return f.data() + i * dim; };

    // k-means++ seeding: each next centre drawn with probability ∝ its squared
    // distance to the nearest centre so far.
    Pcg32 rng(options.seed, 0x5eedc1u);
    std::vector<float> centres(size_t(k) * dim);
    std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
    size_t pick = rng.below(uint32_t(std::min<size_t>(n, UINT32_MAX)));
    for (uint32_t c = 0; c < k; ++c) {
        std::copy_n(feature(pick), dim, centres.data() + size_t(c) * dim);
        double total = 0.0;
        for (size_t i = 0; i < n; ++i) {
            nearest[i] = std::min(nearest[i], distance2(feature(i), feature(pick), dim));
            total += nearest[i];
        }
        if (c + 1 == k)
            break;
        if (!(total > 0.0)) { // every strand sits on a centre: take the next unused index
            pick = (pick + 1) % n;
            continue;
        }
        double target = rng.uniform() * total;
        pick = n - 1;
        for (size_t i = 0; i < n; ++i) {
            target -= nearest[i];
            if (target < 0.0) {
                pick = i;
                break;
            }
        }
    }

    out.assignment.assign(n, UINT32_MAX);
    std::vector<double> best(n);
    std::vector<double> sums(size_t(k) * dim);
    std::vector<size_t> counts(k);
    for (out.iterations = 0; out.iterations < options.maxIterations; ++out.iterations) {
        std::atomic<size_t> next{0}, moved{0};
        runOnThreads(threads, [&] {
            size_t mine = 0;
            for (size_t i; (i = next.fetch_add(256)) < n;)
                for (size_t j = i; j < std::min(n, i + 256); ++j) {
                    double d = std::numeric_limits<double>::infinity();
                    uint32_t arg = 0;
                    for (uint32_t c = 0; c < k; ++c) {
                        const double e =
                            distance2(feature(j), centres.data() + size_t(c) * dim, dim);
                        if (e < d)
                            d = e, arg = c;
                    }
                    best[j] = d;
                    if (out.assignment[j] != arg)
                        out.assignment[j] = arg, ++mine;
                }
            moved += mine;
        });
        if (moved == 0) {
            out.converged = true;
            break;
        }
        std::fill(sums.begin(), sums.end(), 0.0);
        std::fill(counts.begin(), counts.end(), 0);
        for (size_t i = 0; i < n; ++i) {
            const uint32_t c = out.assignment[i];
            ++counts[c];
            const float* x = feature(i);
            for (size_t a = 0; a < dim; ++a)
                sums[size_t(c) * dim + a] += x[a];
        }
        for (uint32_t c = 0; c < k; ++c) {
            float* centre = centres.data() + size_t(c) * dim;
            if (counts[c] == 0) {
                // An empty group restarts on the strand worst served by its
                // own (the lowest index among equals).
                size_t far = 0;
                for (size_t i = 1; i < n; ++i)
                    if (best[i] > best[far])
                        far = i;
                best[far] = 0.0;
                std::copy_n(feature(far), dim, centre);
                continue;
            }
            for (size_t a = 0; a < dim; ++a)
                centre[a] = float(sums[size_t(c) * dim + a] / double(counts[c]));
        }
    }
    // Renumber the groups in order of their first strand, and drop any left
    // empty by the last step.
    std::vector<uint32_t> renumber(k, UINT32_MAX);
    uint32_t used = 0;
    for (uint32_t& a : out.assignment) {
        if (renumber[a] == UINT32_MAX)
            renumber[a] = used++;
        a = renumber[a];
    }
    out.groups = used;
    return out;
}

} // namespace vkh::fit
