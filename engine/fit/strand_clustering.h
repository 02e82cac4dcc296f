#pragma once
// Strands grouped into locks that one generalized cylinder can hold: each
// strand resampled at equal fractions of its arc length, compared point by
// point (so strands that start near each other but run apart, either side of
// a parting, fall into different locks), grouped by k-means (k-means++
// seeding from a PCG32 stream, Lloyd iterations until no strand moves) into
// a given number of locks, or, given an error bound, split in two the
// widest lock first until every lock's spread is within it (bisecting
// k-means: the fewest locks a bound needs, found in one pass).
// Deterministic: the same strands, count and seed give the same groups at any
// thread count (each strand's assignment is its own; sums run in strand order).
//
//   auto shapes = resampleStrands(model, 12);          // strands × 12 points
//   Clustering c = clusterStrands(shapes, {.clusters = 64, .seed = 1});
//   c.assignment[i]                                     // strand i's lock
#include "interchange/strand_files.h"

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace vkh::fit {

// `samples` points of each strand at equal fractions of its arc length (a
// strand of one point, or of zero length, repeats its root).
struct StrandShapes {
    int samples = 0;
    std::vector<glm::dvec3> points; // strand after strand, `samples` each
    std::vector<double> lengths;    // each strand's arc length
    size_t strands() const { return lengths.size(); }
    const glm::dvec3* strand(size_t i) const { return points.data() + i * size_t(samples); }
};

StrandShapes resampleStrands(const StrandModel& model, int samples);

struct ClusteringOptions {
    uint32_t clusters = 64; // with maxSpread: the most locks a split may make
    // > 0: instead of `clusters` locks, split locks in two (the widest
    // first) until no lock's spread exceeds this (model units; lockSpread).
    double maxSpread = 0.0;
    uint64_t seed = 1;
    int maxIterations = 50;
    double rootWeight = 4.0; // the root counts this many times among the samples
    int threads = 0;         // 0: all hardware threads
};

struct Clustering {
    std::vector<uint32_t> assignment; // a group for each strand
    uint32_t groups = 0;              // min(clusters, strands); none is empty
    int iterations = 0;
    bool converged = false;
};

Clustering clusterStrands(const StrandShapes& shapes, const ClusteringOptions& options);

// How widely a lock's strands run about their mean strand: the RMS distance
// of their resampled points from the mean's, model units (0 for one strand).
double lockSpread(const StrandShapes& shapes, const std::vector<uint32_t>& strands);

} // namespace vkh::fit
