# Golden-image cases: NAME|fzt-bake arguments|vkhair render arguments, or
# NAME|@SCENE (relative to the repository)|vkhair render arguments.
# Sourced by tests/golden/run_golden.sh (the test) and tools/update-goldens.sh
# (which rewrites the references, on purpose). Each NAME.png has its tolerance
# in NAME.tolerance.json beside it.
GOLDEN_RENDER_COMMON="--size 256x256 --background 0.18,0.18,0.2,1"
GOLDEN_CASES=(
  "fig7_1_straight|--preset straight --clusters 0 --resolution 64|--elevation 15"
  "fig7_2_curly|--preset curly --clusters 0 --resolution 64|"
  "fig7_3_clustered|--preset curly --resolution 64|"
  "scene_fig7_4|@scenes/fig7_4.json|"
  "scene_fig7_6|@scenes/fig7_6.json|"
  "scene_fig7_7|@scenes/fig7_7.json|"
  "scene_fig7_8|@scenes/fig7_8.json|"
  "scene_fig7_9|@scenes/fig7_9.json|"
  "scene_fig7_10|@scenes/fig7_10.json|"
  "scene_curly|@scenes/curly.json|"
  "scene_straight|@scenes/straight.json|"
  "scene_bob|@scenes/bob.json|"
  "scene_short|@scenes/short.json|"
  "scene_ponytail|@scenes/ponytail.json|"
  "scene_braid|@scenes/braid.json|"
  "scene_fig7_5|@scenes/fig7_5.json|"
  "scene_fur|@scenes/fur.json|"
  "scene_fig7_9_turn|@scenes/fig7_9_turn.json|--frames 20"
  "scene_strands|@tests/data/strands_scene.json|--strand-lod-pixels 0"
  "scene_strands_lod|@tests/data/strands_scene.json|"
)
# Scene images take their size and background from the scene (256², grey).
# scene_strands draws every strand; scene_strands_lod the default strand level
# of detail (a seeded subset of the lock, widened).
