// Discrete LOD levels by decimation — seed 002 §18 (see lod_levels.h).
#include "tessera/scene/lod_levels.h"

#include <cmath>
#include <limits>

#include "tessera/lod/decimate.h"
#include "tessera/lod/mesh_distance.h"

namespace tessera {

Expected<DecimatedLod> addDecimatedLod(Scene& scene, NodeId parent, const TriangleMesh& mesh,
                                       MaterialHandle material, const DecimatedLodOptions& options,
                                       const Transform& local) {
  for (size_t i = 0; i < options.ratios.size(); ++i) {
    double r = options.ratios[i];
    if (!(r > 0 && r < 1) || (i > 0 && !(r < options.ratios[i - 1])))
      return Status::errorf(
          "discrete LOD: ratio {} (#{}) is not in (0, 1) and below the one before", r, i);
  }
  if (!(options.pixel_error > 0) || !std::isfinite(options.pixel_error))
    return Status::errorf("discrete LOD: pixel error {} is not a finite value > 0",
                          options.pixel_error);
  if (!(options.fovy_radians > 0 && options.fovy_radians < M_PI) || options.image_height < 1)
    return Status::errorf("discrete LOD: field of view {} rad / image height {} is not usable",
                          options.fovy_radians, options.image_height);

  // Levels: full detail, then each ratio; one decimation per level (each from the full mesh,
  // so a level never inherits another's placement).
  std::vector<TriangleMesh> meshes{mesh};
  std::vector<double> errors{0.0};
  for (double r : options.ratios) {
    DecimateOptions d;
    d.target_triangles = size_t(std::floor(r * double(mesh.triangleCount())));
    auto level = decimate(mesh, d);
    if (!level) return level.status().withContext("discrete LOD");
    if (level->mesh.triangleCount() >= meshes.back().triangleCount()) continue;  // stuck
    auto e = meshDistance(mesh, level->mesh);
    if (!e) return e.status().withContext("discrete LOD: measuring a level");
    if (!(e->hausdorff > errors.back())) continue;  // would never be chosen
    meshes.push_back(std::move(level->mesh));
    errors.push_back(e->hausdorff);
  }

  const double pixel_angle = 2.0 * std::tan(0.5 * options.fovy_radians) / options.image_height;
  LodParams params;
  params.hysteresis = options.hysteresis;
  Aabb box = Aabb::fromPoints(mesh.positions);
  params.center = box.isEmpty() ? Vec3f{} : box.center();
  const float kFar = std::numeric_limits<float>::max();
  for (size_t i = 0; i < meshes.size(); ++i) {
    float near = i == 0 ? 0.0f : float(errors[i] / (options.pixel_error * pixel_angle));
    float far =
        i + 1 < meshes.size() ? float(errors[i + 1] / (options.pixel_error * pixel_angle)) : kFar;
    params.ranges.push_back({near, far});
  }
  auto lod = scene.addLod(parent, params, local);
  if (!lod) return lod.status();
  DecimatedLod out;
  out.lod = *lod;
  for (size_t i = 0; i < meshes.size(); ++i) {
    out.triangles.push_back(meshes[i].triangleCount());
    MeshHandle h = scene.addMesh(std::move(meshes[i]));
    auto g = scene.addGeometry(*lod, h, material);
    if (!g) return g.status();
    out.levels.push_back(*g);
  }
  out.errors = std::move(errors);
  return out;
}

}  // namespace tessera
