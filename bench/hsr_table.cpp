// The measurements behind docs/hidden-surface.md — seed 004 slides 42–47 ("Analysis of HS
// methods"): every hidden-surface method on the same scenes (separate solids, intersecting
// triangles, a cyclic overlap, transparency, and the default scene's Platonic solids and
// quadrics), with its agreement with the z-buffer (pixels whose visible polygon differs, and
// pixels whose colour differs), its time (median of 7 runs), the view-independent pre-processing,
// and its working memory. Writes a montage of the cyclic and transparent scenes per method.
//
//   build-bench/hsr_table [OUT_DIR]     (OUT_DIR: where the montages go; default: none)
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "../tests/raster/hsr_scenes.h"
#include "tessera/raster/hsr.h"
#include "tessera/raster/hsr_image.h"
#include "tessera/raster/hsr_sort.h"
#include "tessera/raytrace/ray_caster.h"
#include "tessera/render/default_scene.h"
#include "tessera/render/renderer.h"

using namespace tessera;

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Row {
  std::string method;
  uint64_t differing = 0, colour_differing = 0, covered = 0;
  double ms = 0, preprocess_ms = 0;
  uint64_t memory = 0, pixels_written = 0, splits = 0;
  Image image;
};

uint64_t colourDiffering(const Image& a, const Image& b) {
  uint64_t n = 0;
  for (size_t p = 0; p + 3 < a.pixels.size(); p += 4)
    n += !std::equal(&a.pixels[p], &a.pixels[p] + 3, &b.pixels[p]);
  return n;
}

// One method on one scene, 7 timed runs (caches dropped each run, so the time includes the
// pre-processing; preprocess_ms reports that part).
Row measure(const std::string& name, const HsrScene& scene, const test::HsrTestScene& source,
            const HsrResult& reference) {
  Row row;
  row.method = name;
  std::vector<double> times;
  HsrResult r;
  for (int k = 0; k < 7; ++k) {
    const auto t0 = Clock::now();
    if (name == "zbuffer") {
      r = hsrZBuffer(scene);
    } else if (name == "painter") {
      r = hsrPainter(scene);
    } else if (name == "bsp") {
      HsrBspCache cache;
      r = hsrBsp(scene, &cache);
    } else if (name == "scanline") {
      r = hsrScanline(scene);
    } else if (name == "listpriority") {
      HsrListPriorityCache cache;
      r = hsrListPriority(scene, &cache);
    } else if (name == "warnock") {
      r = hsrWarnock(scene, WarnockSplit::kQuadrants);
    } else if (name == "warnock-vertices") {
      r = hsrWarnock(scene, WarnockSplit::kVertices);
    } else if (name == "raycast") {
      // The ray caster sees the draw calls themselves (its own BVH per mesh, built each run);
      // its per-pixel triangle ids are mapped onto the HsrScene's for the comparison.
      RayCaster rc;
      r = hsrBlankResult(scene);
      std::vector<DrawCall> flat = source.calls;
      for (DrawCall& c : flat) c.shading = Shading::kFlat;
      RayCastStats rs;
      if (!rc.render(source.camera, flat, source.lights, {}, {}, r.image, &rs)) return row;
      r.stats.preprocess_ms = rs.build_ms;
      std::vector<std::pair<uint64_t, uint32_t>> key;
      for (size_t i = 0; i < scene.triangles.size(); ++i)
        key.push_back(
            {(uint64_t(scene.triangles[i].object) << 32) | scene.triangles[i].source, uint32_t(i)});
      std::sort(key.begin(), key.end());
      for (size_t p = 0; p < r.visible.size(); ++p) {
        if (rc.buffers().call[p] == kNoHit) continue;
        const uint64_t k2 = (uint64_t(rc.buffers().call[p]) << 32) | rc.buffers().triangle[p];
        auto it = std::lower_bound(key.begin(), key.end(), std::make_pair(k2, 0u));
        if (it != key.end() && it->first == k2) r.visible[p] = it->second;
      }
      r.stats.memory_bytes = r.visible.size() * 12;
    }
    times.push_back(msSince(t0));
  }
  row.ms = median(times);
  row.preprocess_ms = r.stats.preprocess_ms;
  row.memory = r.stats.memory_bytes;
  row.pixels_written = r.stats.pixels_written;
  row.splits = r.stats.splits;
  row.differing = hsrDifferingPixels(r, reference);
  row.colour_differing = colourDiffering(r.image, reference.image);
  for (uint32_t v : reference.visible) row.covered += v != kNoTriangle;
  row.image = std::move(r.image);
  return row;
}

test::HsrTestScene defaultSceneForHsr(int w, int h) {
  // The default scene's meshes and materials as draw calls, seen by its fitted camera.
  static Scene scene = makeDefaultScene();
  scene.update();
  test::HsrTestScene s;
  s.name = "default";
  s.camera = defaultSceneCamera(w, h).value();
  const SceneArrays a = scene.arrays();
  for (size_t k = 0; k < a.size(); ++k) {
    if (a.kind[k] != NodeKind::kGeometry) continue;
    const NodeId id = a.id[k];
    const MaterialHandle mh = scene.materialOf(id);
    const Vec4f colour = mh.valid() ? scene.material(mh).base_color : Vec4f{0.8f, 0.8f, 0.8f, 1};
    test::addMesh(s, scene.mesh(scene.meshOf(id)).mesh, a.world[k], colour);
  }
  test::defaultLights(s);
  return s;
}

Image montage(const std::vector<Row>& rows, int w, int h) {
  const int cols = 4, rws = int((rows.size() + cols - 1) / cols);
  Image out(cols * w, rws * h, 4);
  const uint8_t white[4] = {255, 255, 255, 255};
  out.fill(white);
  for (size_t i = 0; i < rows.size(); ++i) {
    const int ox = int(i % cols) * w, oy = int(i / cols) * h;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        std::copy(rows[i].image.at(x, y), rows[i].image.at(x, y) + 4, out.at(ox + x, oy + y));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out_dir = argc > 1 ? argv[1] : "";
  const std::vector<std::string> methods = {"zbuffer",  "painter",         "bsp",
                                            "scanline", "raycast",         "listpriority",
                                            "warnock",  "warnock-vertices"};
  std::vector<test::HsrTestScene> scenes;
  scenes.push_back(test::solidsScene(320, 200));
  scenes.push_back(test::intersectingScene(200, 160));
  scenes.push_back(test::cyclicScene(200, 200));
  scenes.push_back(test::transparentScene(320, 200));
  scenes.push_back(defaultSceneForHsr(640, 360));
  fmt::print(
      "| scene | triangles | method | visible ≠ z-buffer (px) | colour ≠ (px) | time ms | "
      "pre-processing ms | memory KiB | pixel writes | splits |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const test::HsrTestScene& s : scenes) {
    const HsrScene scene = s.build();
    const HsrResult reference = hsrZBuffer(scene);
    std::vector<Row> rows;
    for (const std::string& m : methods) {
      rows.push_back(measure(m, scene, s, reference));
      const Row& r = rows.back();
      fmt::print("| {} | {} | {} | {} of {} | {} | {:.2f} | {:.2f} | {} | {} | {} |\n", s.name,
                 scene.triangles.size(), r.method, r.differing, r.covered, r.colour_differing, r.ms,
                 r.preprocess_ms, r.memory / 1024, r.pixels_written, r.splits);
    }
    if (!out_dir.empty() &&
        (s.name == "cyclic" || s.name == "transparent" || s.name == "default")) {
      const Image m = montage(rows, scene.width, scene.height);
      const std::string path = out_dir + "/hsr-" + s.name + ".png";
      if (Status st = writePng(path, m); !st) fmt::print(stderr, "{}\n", st.message());
    }
  }
  return 0;
}
