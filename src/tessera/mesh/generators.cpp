// Mesh generators — seed 000 "Platonic Solids" and "Basic Primitives". See generators.h.
#include "tessera/mesh/generators.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "tessera/core/mat.h"

namespace tessera {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3f toFloat(const Vec3d& v) {
  return vecCast<float>(v);
}
Vec3d toDouble(const Vec3f& v) {
  return vecCast<double>(v);
}

// ---- parameter checks -----------------------------------------------------------------------

Status requirePositive(const char* fn, const char* name, double value) {
  if (std::isfinite(value) && value > 0) return Status::ok();
  return Status::errorf("{}: {} = {}, needs a finite value > 0", fn, name, value);
}
Status requireFinite(const char* fn, const char* name, double value) {
  if (std::isfinite(value)) return Status::ok();
  return Status::errorf("{}: {} = {}, needs a finite value", fn, name, value);
}
Status requireFinite(const char* fn, const char* name, const Vec3f& v) {
  if (isFinite(v)) return Status::ok();
  return Status::errorf("{}: {} = ({}, {}, {}), needs finite coordinates", fn, name, v.x, v.y, v.z);
}
Status requireAtLeast(const char* fn, const char* name, int value, int minimum) {
  if (value >= minimum) return Status::ok();
  return Status::errorf("{}: {} = {}, needs at least {}", fn, name, value, minimum);
}
Status requireVertexBudget(const char* fn, const char* resolution, int a, int b,
                           uint64_t vertices) {
  if (vertices <= kMaxGeneratedVertices) return Status::ok();
  return Status::errorf("{}: {} = {}, {} give {} vertices, more than the limit {}", fn, resolution,
                        a, b, vertices, kMaxGeneratedVertices);
}

// ---- parameter grids ------------------------------------------------------------------------

// Triangulates the quads of a (columns × rows) parameter grid. Grid point (i, j) is vertex
// id(i, j); seams and poles are identified by id, and a triangle two of whose corners became
// one vertex (at a pole) is dropped. The quad (i,j) (i+1,j) (i+1,j+1) (i,j+1) is
// counter-clockwise seen from the side P_u × P_v points to, which for every surface here is
// outside. corner(qi, qj, i, j) appends the corner attributes of grid point (i, j) used by the
// quad (qi, qj).
template <typename Id, typename Corner>
void addGridTriangles(TriangleMesh& m, int columns, int rows, Id id, Corner corner) {
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const int pi[4] = {i, i + 1, i + 1, i};
      const int pj[4] = {j, j, j + 1, j + 1};
      uint32_t v[4];
      for (int k = 0; k < 4; ++k) v[k] = id(pi[k], pj[k]);
      const int tris[2][3] = {{0, 1, 2}, {0, 2, 3}};
      for (const auto& t : tris) {
        if (v[t[0]] == v[t[1]] || v[t[1]] == v[t[2]] || v[t[2]] == v[t[0]]) continue;
        m.addTriangle(v[t[0]], v[t[1]], v[t[2]]);
        for (int k : t) corner(i, j, pi[k], pj[k]);
      }
    }
  }
}

// Fan cap around `centre` over the ring ring(0..slices-1); `up` says whether the cap faces +z
// (counter-clockwise seen from above) or −z.
template <typename Ring, typename Corner>
void addCap(TriangleMesh& m, uint32_t centre, int slices, bool up, Ring ring, Corner corner) {
  for (int i = 0; i < slices; ++i) {
    uint32_t a = ring(i), b = ring((i + 1) % slices);
    if (up) {
      m.addTriangle(centre, a, b);
      corner(-1), corner(i), corner(i + 1);
    } else {
      m.addTriangle(centre, b, a);
      corner(-1), corner(i + 1), corner(i);
    }
  }
}

Vec2f capUv(double phi) {
  return {float(0.5 + 0.5 * std::cos(phi)), float(0.5 + 0.5 * std::sin(phi))};
}

// ---- Platonic solids ------------------------------------------------------------------------

std::vector<Vec3d> platonicVertices(int p, int q) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3d> v;
  auto cyclic = [&v](double a, double b, double c) {  // (a,b,c), (c,a,b), (b,c,a)
    v.push_back({a, b, c});
    v.push_back({c, a, b});
    v.push_back({b, c, a});
  };
  if (p == 3 && q == 3) {
    v = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  } else if (p == 3 && q == 4) {
    v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  } else if (p == 4 && q == 3) {
    for (int k = 0; k < 8; ++k)
      v.push_back({k & 1 ? 1.0 : -1.0, k & 2 ? 1.0 : -1.0, k & 4 ? 1.0 : -1.0});
  } else if (p == 3 && q == 5) {
    for (double s1 : {-1.0, 1.0})
      for (double s2 : {-1.0, 1.0}) cyclic(0, s1, s2 * phi);
  } else {  // {5,3}: the cube's corners plus (0, ±1/φ, ±φ) cyclic
    for (int k = 0; k < 8; ++k)
      v.push_back({k & 1 ? 1.0 : -1.0, k & 2 ? 1.0 : -1.0, k & 4 ? 1.0 : -1.0});
    for (double s1 : {-1.0, 1.0})
      for (double s2 : {-1.0, 1.0}) cyclic(0, s1 / phi, s2 * phi);
  }
  for (Vec3d& x : v) x = normalize(x);
  return v;
}

// Faces of the convex hull of points on a sphere whose edges are exactly the shortest pairs (true
// of every regular polyhedron), by gift wrapping: the face left of the directed edge a→b, seen
// from outside, continues with the neighbour c of b whose plane through (a, b, c) has every point
// on its inner side and faces outward. Walking b→c, c→d, … closes the face.
PolygonMesh facesOfRegularHull(const std::vector<Vec3d>& pts) {
  const size_t n = pts.size();
  double edge2 = INFINITY;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) edge2 = std::min(edge2, lengthSquared(pts[i] - pts[j]));
  std::vector<std::vector<uint32_t>> nbr(n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      if (i != j && lengthSquared(pts[i] - pts[j]) <= edge2 * (1 + 1e-9))
        nbr[i].push_back(uint32_t(j));

  auto leftTurn = [&](uint32_t a, uint32_t b) -> uint32_t {
    for (uint32_t c : nbr[b]) {
      if (c == a) continue;
      Vec3d normal = cross(pts[b] - pts[a], pts[c] - pts[b]);
      if (dot(normal, pts[b]) <= 0) continue;  // faces inward: the face on the right of a→b
      bool supporting = true;
      for (const Vec3d& x : pts) supporting = supporting && dot(normal, x - pts[b]) <= 1e-9;
      if (supporting) return c;
    }
    TESSERA_ASSERT(false, "regular hull: no supporting face left of an edge");
    return a;
  };

  PolygonMesh mesh;
  std::vector<std::vector<bool>> used(n, std::vector<bool>(n, false));
  for (uint32_t a = 0; a < n; ++a) {
    for (uint32_t b : nbr[a]) {
      if (used[a][b]) continue;
      std::vector<uint32_t> face{a};
      uint32_t prev = a, cur = b;
      while (cur != a) {
        face.push_back(cur);
        uint32_t next = leftTurn(prev, cur);
        prev = cur;
        cur = next;
        TESSERA_ASSERT(face.size() <= n, "regular hull: face walk does not close");
      }
      for (size_t k = 0; k < face.size(); ++k) used[face[k]][face[(k + 1) % face.size()]] = true;
      mesh.addFace(face);
    }
  }
  for (const Vec3d& x : pts) mesh.positions.push_back(toFloat(x));
  return mesh;
}

// Newell's normal (unnormalised, |N| = twice the area) of a polygon.
Vec3d newellNormal(const PolygonMesh& m, size_t f) {
  auto face = m.face(f);
  Vec3d nrm{};
  for (size_t k = 0; k < face.size(); ++k) {
    Vec3d a = toDouble(m.positions[face[k]]),
          b = toDouble(m.positions[face[(k + 1) % face.size()]]);
    nrm += Vec3d{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
  }
  return nrm;
}

// Per-vertex normals from positions (unit direction from the origin) and flat corner normals.
void setPolyhedronNormals(PolygonMesh& m) {
  m.normals.clear();
  for (const Vec3f& p : m.positions) m.normals.push_back(normalize(p));
  m.corner_normals.clear();
  for (size_t f = 0; f < m.faceCount(); ++f) {
    Vec3f nrm = toFloat(normalize(newellNormal(m, f)));
    for (size_t k = 0; k < m.faceSize(f); ++k) m.corner_normals.push_back(nrm);
  }
}

}  // namespace

Status checkPlatonicSymbol(int p, int q) {
  const double sum = 2.0 / p + 2.0 / q;
  if (p < 3 || q < 3) {
    return Status::errorf(
        "{{{},{}}} is not a Platonic solid: {} = {} < 3, but a face needs at least 3 sides and a "
        "vertex at least 3 faces (p, q ≥ 3); the other condition, 2/p + 2/q > 1 from "
        "V − E + F = 2 with pF = 2E = qV, gives 2/{} + 2/{} = {:.4g}",
        p, q, p < 3 ? "p" : "q", p < 3 ? p : q, p, q, sum);
  }
  // Exact in integers: 2/p + 2/q > 1 ⇔ 2(p + q) > pq.
  const long long lhs = 2 * (static_cast<long long>(p) + q), pq = static_cast<long long>(p) * q;
  if (lhs <= pq) {
    return Status::errorf(
        "{{{},{}}} is not a Platonic solid: V − E + F = 2 with pF = 2E = qV gives "
        "E·(2/p + 2/q − 1) = 2, so a solid needs 2/p + 2/q > 1, but 2/{} + 2/{} = {:.4g}{}",
        p, q, p, q, sum,
        lhs == pq ? ", not > 1: {p,q} then tiles the Euclidean plane instead of closing"
                  : " < 1: {p,q} then tiles the hyperbolic plane instead of closing");
  }
  return Status::ok();
}

Expected<PolygonMesh> platonicSolid(int p, int q) {
  TESSERA_TRY(checkPlatonicSymbol(p, q));
  PolygonMesh mesh = facesOfRegularHull(platonicVertices(p, q));
  setPolyhedronNormals(mesh);
  return mesh;
}

Expected<PolygonMesh> polarDual(const PolygonMesh& convex) {
  const size_t nf = convex.faceCount(), nv = convex.vertexCount();
  for (uint32_t v : convex.indices)
    if (v >= nv) return Status::errorf("polarDual: index {} but only {} vertices", v, nv);

  PolygonMesh dual;
  for (size_t f = 0; f < nf; ++f) {
    Vec3d nrm = normalize(newellNormal(convex, f));
    auto face = convex.face(f);
    Vec3d centroid{};
    for (uint32_t v : face) centroid += toDouble(convex.positions[v]);
    centroid /= double(face.size());
    double d = dot(nrm, centroid);  // the plane n·x = d
    if (!(d > 1e-12)) {
      return Status::errorf(
          "polarDual: face {} lies at signed distance {} from the origin; the polar dual needs "
          "the origin strictly inside every face plane",
          f, d);
    }
    dual.positions.push_back(toFloat(nrm / d));
  }

  // Directed edge a→b → its face; the next face counter-clockwise around v after the face with
  // (u → v → w) is the one holding v → u.
  std::unordered_map<uint64_t, uint32_t> edge_face;
  auto key = [](uint64_t a, uint64_t b) { return (a << 32) | b; };
  std::vector<uint32_t> some_face(nv, UINT32_MAX);
  for (uint32_t f = 0; f < nf; ++f) {
    auto face = convex.face(f);
    for (size_t k = 0; k < face.size(); ++k) {
      uint32_t a = face[k], b = face[(k + 1) % face.size()];
      if (!edge_face.emplace(key(a, b), f).second)
        return Status::errorf("polarDual: edge {}→{} is in more than one face", a, b);
      some_face[a] = f;
    }
  }
  auto predecessor = [&](uint32_t f, uint32_t v) {
    auto face = convex.face(f);
    for (size_t k = 0; k < face.size(); ++k)
      if (face[(k + 1) % face.size()] == v) return face[k];
    return UINT32_MAX;
  };
  std::vector<uint32_t> ring;
  for (uint32_t v = 0; v < nv; ++v) {
    if (some_face[v] == UINT32_MAX) continue;  // unreferenced
    ring.clear();
    uint32_t f = some_face[v];
    do {
      ring.push_back(f);
      auto it = edge_face.find(key(v, predecessor(f, v)));
      if (it == edge_face.end())
        return Status::errorf("polarDual: the fan around vertex {} is open (not a closed solid)",
                              v);
      f = it->second;
      if (ring.size() > nf)
        return Status::errorf("polarDual: the fan around vertex {} does not close", v);
    } while (f != some_face[v]);
    dual.addFace(ring);
  }
  setPolyhedronNormals(dual);
  return dual;
}

Expected<PolygonMesh> platonicDual(int p, int q) {
  auto solid = platonicSolid(p, q);
  if (!solid) return solid.status();
  auto dual = polarDual(*solid);
  if (!dual) return dual.status();
  // Reciprocation about the unit sphere puts the dual vertices at 1/inradius; scale back.
  const float scale = 1.0f / length(dual->positions[0]);
  for (Vec3f& x : dual->positions) x *= scale;
  return dual;
}

// ---- quadric primitives ---------------------------------------------------------------------

Expected<TriangleMesh> sphere(float radius, int slices, int stacks) {
  TESSERA_TRY(requirePositive("sphere", "radius", radius));
  TESSERA_TRY(requireAtLeast("sphere", "slices", slices, 3));
  TESSERA_TRY(requireAtLeast("sphere", "stacks", stacks, 2));
  TESSERA_TRY(requireVertexBudget("sphere", "slices, stacks", slices, stacks,
                                  uint64_t(slices) * uint64_t(stacks - 1) + 2));

  TriangleMesh m;
  auto addVertex = [&](double phi, double theta) {
    Vec3d nrm{std::cos(phi) * std::cos(theta), std::sin(phi) * std::cos(theta), std::sin(theta)};
    m.positions.push_back(toFloat(nrm * double(radius)));
    m.normals.push_back(toFloat(nrm));
  };
  addVertex(0, -kPi / 2);  // south pole: vertex 0
  for (int j = 1; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) addVertex(2 * kPi * i / slices, -kPi / 2 + kPi * j / stacks);
  addVertex(0, kPi / 2);  // north pole: the last vertex
  const uint32_t north = uint32_t(m.positions.size() - 1);

  auto id = [&](int i, int j) -> uint32_t {
    if (j == 0) return 0;
    if (j == stacks) return north;
    return 1 + uint32_t(j - 1) * slices + uint32_t(i % slices);
  };
  auto corner = [&](int qi, int, int i, int j) {
    // A pole belongs to every slice: give its corner the middle of the quad's u range.
    float u = (j == 0 || j == stacks) ? (qi + 0.5f) / slices : float(i) / slices;
    m.corner_uvs.push_back({u, float(j) / stacks});
  };
  addGridTriangles(m, slices, stacks, id, corner);
  return m;
}

Expected<TriangleMesh> cylinder(float radius, float h0, float h1, int slices, int stacks,
                                bool caps) {
  TESSERA_TRY(requirePositive("cylinder", "radius", radius));
  TESSERA_TRY(requireFinite("cylinder", "h0", h0));
  TESSERA_TRY(requireFinite("cylinder", "h1", h1));
  if (!(h1 > h0)) return Status::errorf("cylinder: h0 = {}, h1 = {}, needs h0 < h1", h0, h1);
  TESSERA_TRY(requireAtLeast("cylinder", "slices", slices, 3));
  TESSERA_TRY(requireAtLeast("cylinder", "stacks", stacks, 1));
  TESSERA_TRY(requireVertexBudget("cylinder", "slices, stacks", slices, stacks,
                                  uint64_t(slices) * uint64_t(stacks + 1) + 2));

  TriangleMesh m;
  const Vec3f up{0, 0, 1}, down{0, 0, -1};
  for (int j = 0; j <= stacks; ++j) {
    double h = h0 + (double(h1) - h0) * j / stacks;
    for (int i = 0; i < slices; ++i) {
      double phi = 2 * kPi * i / slices;
      Vec3d radial{std::cos(phi), std::sin(phi), 0};
      m.positions.push_back(toFloat(Vec3d{radius * radial.x, radius * radial.y, h}));
      // A rim vertex is on the side and on a cap: its normal bisects the crease.
      Vec3d nrm = radial;
      if (caps && j == 0) nrm = normalize(radial + toDouble(down));
      if (caps && j == stacks) nrm = normalize(radial + toDouble(up));
      m.normals.push_back(toFloat(nrm));
    }
  }
  auto id = [&](int i, int j) { return uint32_t(j) * slices + uint32_t(i % slices); };
  auto side = [&](int, int, int i, int j) {
    double phi = 2 * kPi * i / slices;
    m.corner_uvs.push_back({float(i) / slices, float(j) / stacks});
    m.corner_normals.push_back({float(std::cos(phi)), float(std::sin(phi)), 0});
  };
  addGridTriangles(m, slices, stacks, id, side);
  if (caps) {
    const uint32_t bottom = uint32_t(m.positions.size());
    m.positions.push_back({0, 0, h0});
    m.normals.push_back(down);
    m.positions.push_back({0, 0, h1});
    m.normals.push_back(up);
    for (bool top : {false, true}) {
      auto ring = [&](int i) { return id(i, top ? stacks : 0); };
      auto corner = [&](int i) {
        m.corner_uvs.push_back(i < 0 ? Vec2f{0.5f, 0.5f} : capUv(2 * kPi * i / slices));
        m.corner_normals.push_back(top ? up : down);
      };
      addCap(m, bottom + (top ? 1 : 0), slices, top, ring, corner);
    }
  }
  return m;
}

Expected<TriangleMesh> cone(float half_angle, float h0, float h1, int slices, int stacks,
                            bool caps) {
  if (!(std::isfinite(half_angle) && half_angle > 0 && half_angle < kPi / 2))
    return Status::errorf("cone: half_angle = {}, needs a value in (0, π/2)", half_angle);
  TESSERA_TRY(requireFinite("cone", "h0", h0));
  TESSERA_TRY(requireFinite("cone", "h1", h1));
  if (!(h0 >= 0 && h1 > h0))
    return Status::errorf("cone: h0 = {}, h1 = {}, needs 0 ≤ h0 < h1", h0, h1);
  TESSERA_TRY(requireAtLeast("cone", "slices", slices, 3));
  TESSERA_TRY(requireAtLeast("cone", "stacks", stacks, 1));
  TESSERA_TRY(requireVertexBudget("cone", "slices, stacks", slices, stacks,
                                  uint64_t(slices) * uint64_t(stacks + 1) + 2));

  const double t = std::tan(double(half_angle)), ca = std::cos(double(half_angle)),
               sa = std::sin(double(half_angle));
  const bool apex = h0 == 0;
  const Vec3f up{0, 0, 1}, down{0, 0, -1};
  // Gradient of x² + y² − tan²α z² on the surface: (cos ψ, sin ψ, −tan α), i.e. outward and
  // down, unit (cos ψ cos α, sin ψ cos α, −sin α).
  auto sideNormal = [&](double psi) { return Vec3d{std::cos(psi) * ca, std::sin(psi) * ca, -sa}; };

  TriangleMesh m;
  if (apex) {
    m.positions.push_back({0, 0, 0});
    m.normals.push_back(down);
  }
  const uint32_t first_ring = apex ? 1 : 0;
  for (int j = apex ? 1 : 0; j <= stacks; ++j) {
    double h = h0 + (double(h1) - h0) * j / stacks;
    for (int i = 0; i < slices; ++i) {
      double psi = 2 * kPi * i / slices;
      m.positions.push_back(toFloat(Vec3d{h * t * std::cos(psi), h * t * std::sin(psi), h}));
      Vec3d nrm = sideNormal(psi);
      if (caps && j == stacks) nrm = normalize(nrm + toDouble(up));
      if (caps && j == 0) nrm = normalize(nrm + toDouble(down));
      m.normals.push_back(toFloat(nrm));
    }
  }
  auto id = [&](int i, int j) -> uint32_t {
    if (apex && j == 0) return 0;
    return first_ring + uint32_t(apex ? j - 1 : j) * slices + uint32_t(i % slices);
  };
  auto side = [&](int qi, int, int i, int j) {
    // The apex has no normal; its corner takes the side normal in the middle of the face.
    bool at_apex = apex && j == 0;
    double psi = 2 * kPi * (at_apex ? qi + 0.5 : double(i)) / slices;
    m.corner_uvs.push_back({at_apex ? (qi + 0.5f) / slices : float(i) / slices, float(j) / stacks});
    m.corner_normals.push_back(toFloat(sideNormal(psi)));
  };
  addGridTriangles(m, slices, stacks, id, side);
  if (caps) {
    for (bool top : {false, true}) {
      if (!top && apex) continue;
      const uint32_t centre = uint32_t(m.positions.size());
      m.positions.push_back({0, 0, top ? h1 : h0});
      m.normals.push_back(top ? up : down);
      auto ring = [&](int i) { return id(i, top ? stacks : 0); };
      auto corner = [&](int i) {
        m.corner_uvs.push_back(i < 0 ? Vec2f{0.5f, 0.5f} : capUv(2 * kPi * i / slices));
        m.corner_normals.push_back(top ? up : down);
      };
      addCap(m, centre, slices, top, ring, corner);
    }
  }
  return m;
}

Expected<TriangleMesh> coneWithRadius(float radius, float height, int slices, int stacks,
                                      bool caps) {
  TESSERA_TRY(requirePositive("cone", "radius", radius));
  TESSERA_TRY(requirePositive("cone", "height", height));
  return cone(float(std::atan(double(radius) / height)), 0, height, slices, stacks, caps);
}

Expected<TriangleMesh> torus(float major_radius, float minor_radius, int major_segments,
                             int minor_segments) {
  TESSERA_TRY(requirePositive("torus", "major_radius", major_radius));
  TESSERA_TRY(requirePositive("torus", "minor_radius", minor_radius));
  if (!(minor_radius < major_radius))
    return Status::errorf(
        "torus: minor_radius = {} ≥ major_radius = {}; the surface would cross itself",
        minor_radius, major_radius);
  TESSERA_TRY(requireAtLeast("torus", "major_segments", major_segments, 3));
  TESSERA_TRY(requireAtLeast("torus", "minor_segments", minor_segments, 3));
  TESSERA_TRY(requireVertexBudget("torus", "major_segments, minor_segments", major_segments,
                                  minor_segments,
                                  uint64_t(major_segments) * uint64_t(minor_segments)));

  TriangleMesh m;
  for (int i = 0; i < major_segments; ++i) {
    double phi = 2 * kPi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      double theta = 2 * kPi * j / minor_segments;
      double w = major_radius + minor_radius * std::cos(theta);
      m.positions.push_back(
          toFloat(Vec3d{std::cos(phi) * w, std::sin(phi) * w, minor_radius * std::sin(theta)}));
      m.normals.push_back(toFloat(Vec3d{std::cos(phi) * std::cos(theta),
                                        std::sin(phi) * std::cos(theta), std::sin(theta)}));
    }
  }
  auto id = [&](int i, int j) {
    return uint32_t(i % major_segments) * minor_segments + uint32_t(j % minor_segments);
  };
  auto corner = [&](int, int, int i, int j) {
    m.corner_uvs.push_back({float(i) / major_segments, float(j) / minor_segments});
  };
  addGridTriangles(m, major_segments, minor_segments, id, corner);
  return m;
}

// ---- boxes ----------------------------------------------------------------------------------

Expected<PolygonMesh> parallelepiped(Vec3f origin, Vec3f e0, Vec3f e1, Vec3f e2) {
  TESSERA_TRY(requireFinite("parallelepiped", "origin", origin));
  TESSERA_TRY(requireFinite("parallelepiped", "e0", e0));
  TESSERA_TRY(requireFinite("parallelepiped", "e1", e1));
  TESSERA_TRY(requireFinite("parallelepiped", "e2", e2));
  const Vec3d d0 = toDouble(e0), d1 = toDouble(e1), d2 = toDouble(e2);
  const double det = dot(d0, cross(d1, d2));
  const double scale = length(d0) * length(d1) * length(d2);
  if (!(std::abs(det) > 1e-9 * scale))
    return Status::errorf(
        "parallelepiped: edge vectors ({}, {}, {}), ({}, {}, {}), ({}, {}, {}) are coplanar "
        "(volume {})",
        e0.x, e0.y, e0.z, e1.x, e1.y, e1.z, e2.x, e2.y, e2.z, det);

  PolygonMesh m;
  for (int k = 0; k < 8; ++k) {
    Vec3d p = toDouble(origin) + d0 * double(k & 1) + d1 * double((k >> 1) & 1) +
              d2 * double((k >> 2) & 1);
    m.positions.push_back(toFloat(p));
  }
  // Vertex k = a + 2b + 4c. For right-handed (e0, e1, e2) these quads are counter-clockwise
  // seen from outside: e.g. the a = 0 face 0→4→6 turns by e2 × e1 = −e0 (e1 × e2 = e0).
  const uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  const Vec2f uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<Vec3d> vertex_normal(8);
  for (const auto& f : faces) {
    uint32_t q[4] = {f[0], f[1], f[2], f[3]};
    if (det < 0) std::swap(q[1], q[3]);
    m.addFace(std::span<const uint32_t>(q, 4));
    Vec3d a = toDouble(m.positions[q[0]]), b = toDouble(m.positions[q[1]]),
          c = toDouble(m.positions[q[2]]);
    Vec3d nrm = normalize(cross(b - a, c - b));
    for (int k = 0; k < 4; ++k) {
      m.corner_normals.push_back(toFloat(nrm));
      m.corner_uvs.push_back(uv[k]);
      vertex_normal[q[k]] += nrm;
    }
  }
  for (const Vec3d& n : vertex_normal) m.normals.push_back(toFloat(normalize(n)));
  return m;
}

Expected<PolygonMesh> box(Vec3f min, Vec3f max) {
  TESSERA_TRY(requireFinite("box", "min", min));
  TESSERA_TRY(requireFinite("box", "max", max));
  if (!(min.x < max.x && min.y < max.y && min.z < max.z))
    return Status::errorf("box: min = ({}, {}, {}), max = ({}, {}, {}), needs min < max in x, y, z",
                          min.x, min.y, min.z, max.x, max.y, max.z);
  return parallelepiped(min, {max.x - min.x, 0, 0}, {0, max.y - min.y, 0}, {0, 0, max.z - min.z});
}

Expected<PolygonMesh> slabBox(const std::array<Vec3f, 3>& normals, Vec3f a, Vec3f b) {
  for (int i = 0; i < 3; ++i) {
    TESSERA_TRY(requireFinite("slabBox",
                              i == 0   ? "normals[0]"
                              : i == 1 ? "normals[1]"
                                       : "normals[2]",
                              normals[i]));
  }
  TESSERA_TRY(requireFinite("slabBox", "a", a));
  TESSERA_TRY(requireFinite("slabBox", "b", b));
  for (int i = 0; i < 3; ++i)
    if (!(a[i] < b[i]))
      return Status::errorf("slabBox: a[{}] = {}, b[{}] = {}, needs a < b", i, a[i], i, b[i]);
  const Mat3d n = Mat3d::fromRows(toDouble(normals[0]), toDouble(normals[1]), toDouble(normals[2]));
  const double scale = length(n[0]) * length(n[1]) * length(n[2]);
  auto inv = inverse(n, 1e-9 * scale);
  if (!inv) return Status::error("slabBox: the three normals are coplanar (no bounded box)");
  // x = N⁻¹ c: the corner c = a is the origin; raising c_k from a_k to b_k moves along column k.
  Vec3d origin = *inv * toDouble(a);
  Vec3d e[3];
  for (int k = 0; k < 3; ++k) e[k] = inv->column(k) * (double(b[k]) - a[k]);
  return parallelepiped(toFloat(origin), toFloat(e[0]), toFloat(e[1]), toFloat(e[2]));
}

// ---- geodesic sphere and Möbius strip -------------------------------------------------------

Expected<TriangleMesh> geodesicSphere(float radius, int subdivisions) {
  TESSERA_TRY(requirePositive("geodesicSphere", "radius", radius));
  if (subdivisions < 0 || subdivisions > 10)
    return Status::errorf("geodesicSphere: subdivisions = {}, needs 0 ≤ subdivisions ≤ 10",
                          subdivisions);
  auto ico = platonicSolid(3, 5);
  std::vector<Vec3d> pts;
  for (const Vec3f& p : ico->positions) pts.push_back(toDouble(p));
  std::vector<uint32_t> tris = ico->indices;

  // Each pass splits (a, b, c) into (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca): the
  // same orientation. Midpoints are shared through an edge map, so the result stays closed.
  for (int s = 0; s < subdivisions; ++s) {
    std::unordered_map<uint64_t, uint32_t> mid;
    mid.reserve(tris.size());
    auto midpoint = [&](uint32_t a, uint32_t b) {
      uint64_t k = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, inserted] = mid.emplace(k, uint32_t(pts.size()));
      if (inserted) pts.push_back(normalize(pts[a] + pts[b]));
      return it->second;
    };
    std::vector<uint32_t> next;
    next.reserve(tris.size() * 4);
    for (size_t t = 0; t < tris.size(); t += 3) {
      uint32_t a = tris[t], b = tris[t + 1], c = tris[t + 2];
      uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      for (uint32_t v : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca}) next.push_back(v);
    }
    tris.swap(next);
  }

  TriangleMesh m;
  for (const Vec3d& p : pts) {
    m.positions.push_back(toFloat(p * double(radius)));
    m.normals.push_back(toFloat(p));
  }
  m.indices = tris;
  // Spherical uv per corner; a triangle straddling the u = 0/1 seam gets its small u's lifted by
  // 1, and a corner at a pole takes the mean u of the other two.
  for (size_t t = 0; t < tris.size(); t += 3) {
    float u[3], v[3];
    bool pole[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3d& p = pts[tris[t + k]];
      pole[k] = std::abs(p.z) > 1 - 1e-12;
      double uu = std::atan2(p.y, p.x) / (2 * kPi);
      u[k] = float(uu < 0 ? uu + 1 : uu);
      v[k] = float(std::asin(std::clamp(p.z, -1.0, 1.0)) / kPi + 0.5);
    }
    float lo = 2, hi = -1;
    for (int k = 0; k < 3; ++k)
      if (!pole[k]) lo = std::min(lo, u[k]), hi = std::max(hi, u[k]);
    if (hi - lo > 0.5f)
      for (int k = 0; k < 3; ++k)
        if (!pole[k] && u[k] < 0.5f) u[k] += 1;
    for (int k = 0; k < 3; ++k) {
      if (pole[k]) {
        float sum = 0;
        int count = 0;
        for (int o = 0; o < 3; ++o)
          if (!pole[o]) sum += u[o], ++count;
        u[k] = count ? sum / count : 0.5f;
      }
      m.corner_uvs.push_back({u[k], v[k]});
    }
  }
  return m;
}

Expected<TriangleMesh> moebiusStrip(float radius, float half_width, int segments,
                                    int width_segments) {
  TESSERA_TRY(requirePositive("moebiusStrip", "radius", radius));
  TESSERA_TRY(requirePositive("moebiusStrip", "half_width", half_width));
  if (!(half_width < radius))
    return Status::errorf(
        "moebiusStrip: half_width = {} ≥ radius = {}; the strip would cross its own axis",
        half_width, radius);
  TESSERA_TRY(requireAtLeast("moebiusStrip", "segments", segments, 3));
  TESSERA_TRY(requireAtLeast("moebiusStrip", "width_segments", width_segments, 1));
  TESSERA_TRY(requireVertexBudget("moebiusStrip", "segments, width_segments", segments,
                                  width_segments,
                                  uint64_t(segments) * (uint64_t(width_segments) + 1)));

  const double R = radius, w = half_width;
  auto point = [&](double u, double v) {
    double s = R + v * std::cos(u / 2);
    return Vec3d{s * std::cos(u), s * std::sin(u), v * std::sin(u / 2)};
  };
  // N = P_u × P_v, with P_v = (cos(u/2) cos u, cos(u/2) sin u, sin(u/2)) and P_u differentiated
  // likewise; N(u + 2π, −v) = −N(u, v), the twist that makes the strip one-sided.
  auto normal = [&](double u, double v) {
    double c = std::cos(u / 2), s = std::sin(u / 2), s_r = R + v * c;
    Vec3d pu{-0.5 * v * s * std::cos(u) - s_r * std::sin(u),
             -0.5 * v * s * std::sin(u) + s_r * std::cos(u), 0.5 * v * c};
    Vec3d pv{c * std::cos(u), c * std::sin(u), s};
    return normalize(cross(pu, pv));
  };
  auto uAt = [&](int i) { return 2 * kPi * i / segments; };
  auto vAt = [&](int j) { return -w + 2 * w * j / width_segments; };

  TriangleMesh m;
  for (int i = 0; i < segments; ++i)
    for (int j = 0; j <= width_segments; ++j) {
      m.positions.push_back(toFloat(point(uAt(i), vAt(j))));
      m.normals.push_back(toFloat(normal(uAt(i), vAt(j))));
    }
  const uint32_t column = uint32_t(width_segments) + 1;
  auto id = [&](int i, int j) -> uint32_t {
    if (i == segments) return uint32_t(width_segments - j);  // (2π, v) = (0, −v)
    return uint32_t(i) * column + uint32_t(j);
  };
  auto corner = [&](int, int, int i, int j) {
    m.corner_uvs.push_back({float(i) / segments, float(j) / width_segments});
    m.corner_normals.push_back(toFloat(normal(uAt(i), vAt(j))));
  };
  addGridTriangles(m, segments, width_segments, id, corner);
  return m;
}

}  // namespace tessera
