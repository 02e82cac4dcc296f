#!/usr/bin/env python3
"""Valid but extreme inputs, and refusals that must come fast: each run once,
printing its wall time, peak memory (RSS) and exit status. A benchmark, not a
test: these take minutes and gigabytes, so CI (and its AddressSanitizer stage)
never runs them. Figures go to docs/BENCHMARKS.md ("Extreme inputs").

  tools/extreme_inputs.py [BUILD_DIR] [--only NAME ...]     (default BUILD_DIR: build)
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load_scene(name):
    path = os.path.join(ROOT, "scenes", name)
    text = "".join(l for l in open(path) if not l.lstrip().startswith("//"))
    scene = json.loads(text)
    for node in scene.get("nodes", []):  # files relative to scenes/, made absolute
        for kind in ("mesh", "strands"):
            if kind in node and not os.path.isabs(node[kind]["file"]):
                node[kind]["file"] = os.path.join(ROOT, "scenes", node[kind]["file"])
    return scene


def write(tmp, name, scene):
    path = os.path.join(tmp, name + ".json")
    json.dump(scene, open(path, "w"), indent=1)
    return path


def cases(build, tmp):
    vkhair = os.path.join(build, "engine", "vkhair")
    bake = os.path.join(build, "texelgen", "fzt-bake")
    out = lambda name: os.path.join(tmp, name)

    s = load_scene("straight.json")
    s["nodes"][0]["grow"]["count"] = 4096
    yield "grow-4096", "grow.count 4096 on the head, 256²", [
        vkhair, "render", write(tmp, "grow4096", s), "-o", out("grow.png"), "-q"]

    s = load_scene("bob.json")
    for node in s["nodes"]:
        if "grow" in node:
            node["grow"]["count"] = 800
    yield "grow-800", "bob with 800 grown clusters, 256² (the most that fit lavapipe)", [
        vkhair, "render", write(tmp, "grow800", s), "-o", out("grow800.png"), "-q"]

    s = load_scene("fig7_5.json")
    s["nodes"][0]["drape"]["grid"] = 256
    yield "drape-256", "a 256 × 256 drape grid (4000 steps at most)", [
        vkhair, "drape", write(tmp, "drape256", s)]

    s = load_scene("fig7_5.json")
    s["nodes"][0]["drape"].update(grid=256, steps=6000, centre=[3, 0.93, 0])
    yield "drape-beside", "the same grid dropped beside the head (refused)", [
        vkhair, "drape", write(tmp, "drapebeside", s)]

    yield "frame-4096", "fig7_9 at 4096² (its antialias 2 lowered to fit, with a warning)", [
        vkhair, "render", os.path.join(ROOT, "scenes", "fig7_9.json"), "-o", out("big.png"),
        "--size", "4096x4096", "-q"]

    yield "frame-4096-aa4", "fig7_9 at 4096², --antialias 4 asked for (refused: 4 GiB)", [
        vkhair, "render", os.path.join(ROOT, "scenes", "fig7_9.json"), "-o", out("big.png"),
        "--size", "4096x4096", "--antialias", "4", "-q"]

    yield "export-fig7_9", "vkhair export fig7_9 --hair (every strand)", [
        vkhair, "export", os.path.join(ROOT, "scenes", "fig7_9.json"), "--hair", out("e.hair")]

    s = load_scene("fig7_9.json")
    s["attributes"]["repeatLength"] = 1e-4
    yield "export-tiny-repeat", "export with repeatLength 1e-4 (refused: over 2^26 points)", [
        vkhair, "export", write(tmp, "tinyrepeat", s), "--hair", out("t.hair")]

    yield "bake-512", "fzt-bake --resolution 512 (curly)", [
        bake, "--preset", "curly", "--resolution", "512", "-o", out("big.fzt"), "-q"]


def run(argv):
    start = time.monotonic()
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = p.stderr.read().decode(errors="replace")
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.monotonic() - start
    return wall, usage.ru_maxrss / 1024.0, os.waitstatus_to_exitcode(status), err


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build", nargs="?", default=os.path.join(ROOT, "build"))
    ap.add_argument("--only", nargs="*", help="run only these cases")
    args = ap.parse_args()
    os.environ.setdefault("MESA_VK_IGNORE_CONFORMANCE_WARNING", "1")
    with tempfile.TemporaryDirectory() as tmp:
        print("%-20s %9s %10s %5s  %s" % ("case", "wall s", "peak MiB", "exit", "what"))
        for name, what, argv in cases(args.build, tmp):
            if args.only and name not in args.only:
                continue
            wall, rss, code, err = run(argv)
            print("%-20s %9.1f %10.0f %5d  %s" % (name, wall, rss, code, what), flush=True)
            last = [l for l in err.splitlines() if l.strip()][-1:]
            if last:
                print("%20s   %s" % ("", last[0][:160]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
