// tessera generate KIND -o OUT — writes a generated mesh: a Platonic solid from its Schläfli
// symbol (or its dual), or a primitive from the seed's parametric forms.
#include <fmt/format.h>

#include "command.h"
#include "tessera/mesh/generators.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::cli {
namespace {

struct GenerateOptions {
  std::string kind;
  std::string output;
  std::string schlafli = "4,3";
  bool dual = false;
  int resolution = 32;
  int subdivisions = 3;
  float radius = 1.0f;
  float minor_radius = 0.35f;
  float height = 2.0f;
  bool ascii = false;
};

Expected<PolygonMesh> generate(const GenerateOptions& o) {
  auto poly = [](Expected<TriangleMesh> m) -> Expected<PolygonMesh> {
    if (!m) return m.status();
    return toPolygonMesh(*m);
  };
  const int n = o.resolution;
  if (o.kind == "platonic") {
    int p = 0, q = 0;
    char comma = 0;
    if (std::sscanf(o.schlafli.c_str(), "%d%c%d", &p, &comma, &q) != 3 || comma != ',')
      throw UsageError{fmt::format("--schlafli wants p,q (e.g. 3,5), not '{}'", o.schlafli)};
    if (Status s = checkPlatonicSymbol(p, q); !s) throw UsageError{s.message()};
    return o.dual ? platonicDual(p, q) : platonicSolid(p, q);
  }
  if (o.kind == "sphere") return poly(sphere(o.radius, n, std::max(2, n / 2)));
  if (o.kind == "geodesic") return poly(geodesicSphere(o.radius, o.subdivisions));
  if (o.kind == "cylinder") return poly(cylinder(o.radius, 0, o.height, n, 1, true));
  if (o.kind == "cone") return poly(coneWithRadius(o.radius, o.height, n, 1, true));
  if (o.kind == "torus") return poly(torus(o.radius, o.minor_radius, n, std::max(3, n / 2)));
  if (o.kind == "box")
    return box({-o.radius, -o.radius, -o.radius}, {o.radius, o.radius, o.radius});
  if (o.kind == "moebius")
    return poly(moebiusStrip(o.radius, o.minor_radius, n, std::max(1, n / 8)));
  throw UsageError{fmt::format("unknown kind '{}'", o.kind)};
}

int run(const GenerateOptions& o) {
  auto mesh = generate(o);
  if (!mesh) {
    // Parameters are the user's input: a bad one is a usage error.
    throw UsageError{mesh.error()};
  }
  io::WriteOptions wo;
  wo.ascii = o.ascii;
  if (Status s = io::writeMesh(o.output, *mesh, wo); !s) {
    fmt::print(stderr, "tessera generate: {}\n", s.message());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

Action addGenerate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Write a generated mesh: a Platonic solid or a parametric primitive");
  sub->add_option("kind", o->kind,
                  "platonic, sphere, geodesic, cylinder, cone, torus, box, moebius")
      ->required()
      ->check(CLI::IsMember(
          {"platonic", "sphere", "geodesic", "cylinder", "cone", "torus", "box", "moebius"}));
  sub->add_option("-o,--output", o->output, "Output mesh file (.off .obj .stl .ply)")->required();
  sub->add_option("--schlafli", o->schlafli, "Platonic solid {p,q} as p,q: 3,3 3,4 4,3 3,5 5,3")
      ->capture_default_str();
  sub->add_flag("--dual", o->dual, "Platonic: write the dual solid (built by polar reciprocation)");
  sub->add_option("--resolution", o->resolution, "Segments around the main circle")
      ->capture_default_str();
  sub->add_option("--subdivisions", o->subdivisions, "Geodesic sphere: subdivision steps")
      ->capture_default_str();
  sub->add_option("--radius", o->radius, "Radius (torus: major radius; box: half size)")
      ->capture_default_str();
  sub->add_option("--minor-radius", o->minor_radius, "Torus tube radius / Moebius half width")
      ->capture_default_str();
  sub->add_option("--height", o->height, "Cylinder and cone height")->capture_default_str();
  sub->add_flag("--ascii", o->ascii, "STL/PLY: write ascii instead of binary");
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
