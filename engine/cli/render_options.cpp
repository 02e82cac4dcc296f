#include "engine/cli/render_flags.h"

#include <CLI/CLI.hpp>

namespace vkh {

void addRenderOptions(CLI::App* c, RenderFlags& s) {
    c->add_option("scene", s.scene,
                  "Scene file (.json, docs/scene-format.md), or a strand model (.hair, .data) "
                  "to show on its own, framed from the front");
    c->add_option("--strand-width", s.strandWidth,
                  "A strand model's strands: every one this wide, model units (default: the "
                  "file's thickness; a .data file has none: 1/4000 of the model's extent)")
        ->check(CLI::Range(0.0, 1.0));
    c->add_option("--fzt", s.fzt, "Render a bare fuzzy texture (.fzt) standing on the origin");
    c->add_option("--shadows", s.shadows,
                  "Light through hair: self-shadowing, hair shadowing meshes and meshes hair, "
                  "and ambient occlusion, from a density grid (scene files only; overrides a "
                  "scene's \"shadows\")")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    c->add_option("--shadow-resolution", s.shadowResolution,
                  "Voxels along the shadow grid's longest side (memory: n³ × 8 bytes at most)")
        ->check(CLI::Range(8u, 256u))
        ->capture_default_str();
    c->add_option("--cluster-slice-pixels", s.slicePixels,
                  "Cluster level of detail: at most one slice per this many pixels of a "
                  "cluster's width on screen (0 = every --slice-degrees step, as the thesis)")
        ->check(CLI::Range(0.0, 64.0))
        ->capture_default_str();
    c->add_option("--cluster-span-pixels", s.spanPixels,
                  "Cluster level of detail along the length: stretches are sliced as one where "
                  "the contours between lie within this many pixels (0 = every stretch)")
        ->check(CLI::Range(0.0, 16.0))
        ->capture_default_str();
    c->add_option("--merge-slices", s.mergeSlices,
                  "Merged cluster slices: each drawn slice samples this many along the eye ray "
                  "and appends one node (1 = a node a slice; fewer fragments and nodes, the "
                  "same samples)")
        ->check(CLI::Range(1u, 4u))
        ->capture_default_str();
    c->add_option("--slice-degrees", s.sliceDegrees,
                  "Contour angle between cluster slices, degrees (default 5)")
        ->check(CLI::Range(0.5, 45.0));
    c->add_option("--size", s.size, "Image size WxH, pixels (a scene: its own, unless given)")
        ->capture_default_str();
    c->add_option("--antialias", s.antialias,
                  "Antialiasing: samples a pixel along each axis; the frame is rendered N times "
                  "wider and higher and box-filtered down, which costs about N² the time and "
                  "memory (a scene: its own, unless given)")
        ->check(CLI::Range(1u, 4u))
        ->capture_default_str();
    c->add_option("--azimuth", s.azimuth,
                  "Camera orbit: degrees about +Y from +Z (a scene: its camera, unless given)")
        ->capture_default_str();
    c->add_option(
         "--elevation", s.elevation,
         "Camera orbit: degrees above the ground plane (a scene: its camera, unless given)")
        ->capture_default_str();
    c->add_option(
         "--distance", s.distance,
         "Camera orbit: distance from the target, scene units (a scene: its camera, unless given)")
        ->capture_default_str();
    c->add_option("--target", s.target, "Camera target X,Y,Z (a scene: its camera, unless given)")
        ->capture_default_str();
    c->add_option("--eye", s.eye, "Camera position X,Y,Z (overrides the orbit)");
    c->add_option("--up", s.up, "Camera up vector X,Y,Z (a scene: its camera, unless given)")
        ->capture_default_str();
    c->add_option("--fov", s.fov,
                  "Vertical field of view, degrees (a scene: its camera, unless given)")
        ->capture_default_str();
    c->add_option(
        "--light", s.lights,
        "A light, repeatable, up to 4: dir:X,Y,Z[:R,G,B][:noshadow] (direction to the light; "
        "the first two shadowed ones are shadowed by hair and meshes) or "
        "point:X,Y,Z[:R,G,B]; replaces the default key and fill lights");
    c->add_option("--hair-color", s.hairColor,
                  "Hair albedo R,G,B, linear (default 0.55,0.36,0.2; given, it overrides every "
                  "hair material of a scene, as the other shading flags do)");
    // The ranges a scene's attributes take (docs/scene-format.md).
    c->add_option("--ambient", s.ambient, "Ambient term (default 0.12)")
        ->check(CLI::Range(0.0, 10.0));
    c->add_option("--kd", s.kd,
                  "Kajiya-Kay diffuse coefficient Kd (default 0.88: with the ambient 0.12 a lit "
                  "strand returns its albedo)")
        ->check(CLI::Range(0.0, 10.0));
    c->add_option("--ks", s.ks, "Kajiya-Kay specular coefficient (default 0.3)")
        ->check(CLI::Range(0.0, 10.0));
    c->add_option("--exponent", s.exponent, "Kajiya-Kay Phong exponent p (default 40)")
        ->check(CLI::Range(0.0, 10000.0));
    c->add_option("--hair-model", s.hairModel,
                  "Hair shading: kajiya-kay (thesis eq. 6.1-6.2) or lobes (R, TRT, TT after "
                  "Marschner et al.; default kajiya-kay, a scene's \"model\" otherwise)")
        ->check(CLI::IsMember({"kajiya-kay", "lobes"}));
    c->add_option("--lobe-shift", s.lobeShift, "Lobes: R highlight shift towards the root, degrees")
        ->check(CLI::Range(-45.0, 45.0))
        ->capture_default_str();
    c->add_option("--lobe-width", s.lobeWidth, "Lobes: R highlight width, degrees")
        ->check(CLI::Range(0.5, 60.0))
        ->capture_default_str();
    c->add_option("--transmission", s.transmission, "Lobes: TT strength (light from behind)")
        ->check(CLI::Range(0.0, 10.0))
        ->capture_default_str();
    c->add_option("--density-scale", s.densityScale,
                  "Optical depth per unit density per cell crossed (default 1)")
        ->check(CLI::Range(0.0, 1000.0));
    c->add_option("--slice-spacing", s.sliceSpacing,
                  "Slice spacing in cells crossed along the view (1 = one slice per cell)")
        ->check(CLI::Range(0.05, 16.0))
        ->capture_default_str();
    c->add_option("--alpha-cutoff", s.alphaCutoff, "Samples fainter than this are dropped")
        ->check(CLI::Range(0.0, 0.5));
    c->add_option("--mesh-lod-pixels", s.meshLodPixels,
                  "Draw meshes at the coarsest level of detail whose error is at most this many "
                  "pixels (0: always the full mesh; the viewer uses 1 while the camera moves)")
        ->check(CLI::Range(0.0, 64.0))
        ->capture_default_str();
    c->add_option("--strand-lod-pixels", s.strandLodPixels,
                  "Explicit strands thinner than this many pixels are drawn as a random, "
                  "seeded subset, each kept strand widened so that every pixel's expected "
                  "coverage is the full strands' (stochastic simplification; fewer "
                  "fragments, some noise); 0: every strand")
        ->check(CLI::Range(0.0, 16.0))
        ->capture_default_str();
    c->add_option("--cluster-strand-pixels", s.clusterStrandPixels,
                  "Clusters seen so close that one of their texture's cells covers more than "
                  "this many pixels are drawn as the texture's own strands (those `vkhair "
                  "export --hair` writes), which hold up where a volume of cells would show "
                  "as soft ribbons; 0: always as volumes (a scene: its "
                  "image.clusterStrandPixels, unless given). One still frame: frames of a "
                  "moving scene, turntables and the viewer draw volumes")
        ->check(CLI::Range(0.0, 1000.0))
        ->capture_default_str();
    c->add_option("--node-pool-mib", s.nodePoolMiB,
                  "Per-pixel list node pool, MiB; frames that need more are rendered in buckets")
        ->check(CLI::Range(0.0625, 2048.0))
        ->capture_default_str();
    c->add_option("--background", s.background,
                  "R,G,B,A (linear, straight) or 'transparent' (a scene: its own, unless given)")
        ->capture_default_str();
    c->add_flag("--validate", s.validate, "Enable the Vulkan validation layer");
    c->add_option("--device", s.device,
                  "Vulkan device: index or part of its name (default: $VKHAIR_DEVICE, then the "
                  "first discrete GPU)");
    c->add_flag("--json", s.json, "Print statistics as JSON");
    c->add_flag("-q,--quiet", s.quiet,
                "No progress lines on stderr (they appear only on a terminal, for work over a "
                "second: baking, growing, draping, rendering)");
}

} // namespace vkh
