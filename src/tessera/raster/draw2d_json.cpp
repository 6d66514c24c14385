// JSON input of `tessera draw2d` — seed 004 slides 1–12 (the shapes it draws). Schema and
// limits in draw2d_json.h; messages in the form of the JSON scenes (scene/json_scene.cpp):
// "file: /json/pointer: what, got value".
#include "tessera/raster/draw2d_json.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <system_error>

#include "tessera/mesh/io/mesh_io.h"
#include "tessera/scene/detail/json_parse.h"

namespace tessera {
namespace {

using nlohmann::json;

// Largest |coordinate| of a polygon vertex: the one of lines, so outlines can be drawn too.
constexpr double kMaxCoordinate = kMaxLineCoordinate;

// Short description of a value for "expected X, got Y". Arrays and objects are summarised, not
// dumped: dumping is recursive, and a hostile document may nest a million levels deep.
std::string describe(const json& j) {
  if (j.is_array()) return fmt::format("an array of {} elements", j.size());
  if (j.is_object()) return "an object";
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

// JSON pointer escaping of a key (RFC 6901).
std::string escapeKey(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

class Parser {
 public:
  Parser(const std::string& name, const Draw2dLimits& limits) : name_(name), limits_(limits) {}

  Expected<Drawing2d> document(const json& doc) {
    Drawing2d d;
    const json* shapes = &doc;
    std::string base;
    if (doc.is_object()) {
      TESSERA_TRY(checkKeys(doc, "", {"size", "background", "shapes"}));
      if (!doc.contains("shapes")) return fail("", "expected a \"shapes\" array");
      shapes = &doc["shapes"];
      base = "/shapes";
      if (doc.contains("size")) {
        const json& s = doc["size"];
        if (!s.is_array() || s.size() != 2) return fail("/size", "expected [width, height]", s);
        auto w = integer(s[0], "/size/0", 1, limits_.max_side);
        if (!w) return w.status();
        auto h = integer(s[1], "/size/1", 1, limits_.max_side);
        if (!h) return h.status();
        d.size = Vec2i{int32_t(*w), int32_t(*h)};
      }
      if (doc.contains("background")) {
        auto c = color(doc["background"], "/background");
        if (!c) return c.status();
        d.background = *c;
      }
    } else if (!doc.is_array()) {
      return fail("", "expected an array of shapes or an object with \"shapes\"", doc);
    }
    if (!shapes->is_array()) return fail(base, "expected an array of shapes", *shapes);
    if (shapes->size() > limits_.max_shapes)
      return fail(base, fmt::format("more than {} shapes", limits_.max_shapes));
    for (size_t i = 0; i < shapes->size(); ++i) {
      std::string path = fmt::format("{}/{}", base, i);
      auto s = shape((*shapes)[i], path);
      if (!s) return s.status();
      d.shapes.push_back(std::move(*s));
      d.paths.push_back(std::move(path));
    }
    return d;
  }

 private:
  Status fail(const std::string& path, const std::string& what) const {
    return Status::errorf("{}: {}: {}", name_, path.empty() ? "/" : path, what);
  }
  Status fail(const std::string& path, const std::string& expected, const json& got) const {
    return fail(path, fmt::format("{}, got {}", expected, describe(got)));
  }

  Status checkKeys(const json& j, const std::string& path,
                   std::initializer_list<const char*> allowed) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (std::find_if(allowed.begin(), allowed.end(),
                       [&](const char* k) { return it.key() == k; }) != allowed.end())
        continue;
      std::string list;
      for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
      return fail(path + "/" + escapeKey(it.key()),
                  "unknown field (expected one of: " + list + ")");
    }
    return Status::ok();
  }

  Expected<double> number(const json& j, const std::string& path, double limit) const {
    if (!j.is_number()) return fail(path, "expected a number", j);
    const double v = j.get<double>();
    if (!std::isfinite(v) || std::abs(v) > limit)
      return fail(path, fmt::format("expected a finite number in -{0}..{0}", limit), j);
    return v;
  }

  Expected<int64_t> integer(const json& j, const std::string& path, int64_t lo, int64_t hi) const {
    const std::string expected = fmt::format("expected an integer in {}..{}", lo, hi);
    if (!j.is_number()) return fail(path, expected, j);
    if (j.is_number_integer()) {  // exact, whatever its size
      if (j.is_number_unsigned() ? j.get<uint64_t>() > uint64_t(hi)
                                 : (j.get<int64_t>() < lo || j.get<int64_t>() > hi))
        return fail(path, expected, j);
      return j.get<int64_t>();
    }
    const double v = j.get<double>();
    if (!std::isfinite(v) || std::floor(v) != v || v < double(lo) || v > double(hi))
      return fail(path, expected, j);
    return int64_t(v);
  }

  Expected<Color8> color(const json& j, const std::string& path) const {
    if (!j.is_array() || (j.size() != 3 && j.size() != 4))
      return fail(path, "expected a colour [r, g, b] or [r, g, b, a] of integers 0..255", j);
    uint8_t c[4] = {0, 0, 0, 255};
    for (size_t i = 0; i < j.size(); ++i) {
      auto v = integer(j[i], fmt::format("{}/{}", path, i), 0, 255);
      if (!v) return v.status();
      c[i] = uint8_t(*v);
    }
    return Color8{c[0], c[1], c[2], c[3]};
  }

  template <typename E>
  Expected<E> choice(const json& j, const std::string& path,
                     std::initializer_list<std::pair<const char*, E>> options) const {
    std::string list;
    for (const auto& [k, e] : options) {
      if (j.is_string() && j.get_ref<const std::string&>() == k) return e;
      list += (list.empty() ? "\"" : ", \"") + std::string(k) + "\"";
    }
    return fail(path, "expected one of " + list, j);
  }

  Expected<Contour2d> contour(const json& j, const std::string& path) {
    if (!j.is_array() || j.size() < 3)
      return fail(path, "expected a contour of at least 3 points [[x, y], ...]", j);
    if (vertices_ + j.size() > limits_.max_vertices)
      return fail(path, fmt::format("more than {} vertices in the document", limits_.max_vertices));
    vertices_ += j.size();
    Contour2d c;
    c.reserve(j.size());
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string p = fmt::format("{}/{}", path, i);
      const json& v = j[i];
      if (!v.is_array() || v.size() != 2) return fail(p, "expected a point [x, y]", v);
      auto x = number(v[0], p + "/0", kMaxCoordinate);
      if (!x) return x.status();
      auto y = number(v[1], p + "/1", kMaxCoordinate);
      if (!y) return y.status();
      c.push_back({*x, *y});
    }
    return c;
  }

  // One contour [[x, y], ...] or a list of them [[[x, y], ...], ...].
  Expected<std::vector<Contour2d>> contours(const json& j, const std::string& path) {
    if (!j.is_array() || j.empty())
      return fail(path, "expected a contour [[x, y], ...] or a list of contours", j);
    std::vector<Contour2d> out;
    const bool many = j[0].is_array() && !j[0].empty() && j[0][0].is_array();
    if (!many) {
      auto c = contour(j, path);
      if (!c) return c.status();
      out.push_back(std::move(*c));
      return out;
    }
    for (size_t i = 0; i < j.size(); ++i) {
      auto c = contour(j[i], fmt::format("{}/{}", path, i));
      if (!c) return c.status();
      out.push_back(std::move(*c));
    }
    return out;
  }

  Expected<FillRule> rule(const json& j, const std::string& path) const {
    if (!j.contains("rule")) return FillRule::kEvenOdd;
    return choice<FillRule>(j["rule"], path + "/rule",
                            {{"evenodd", FillRule::kEvenOdd}, {"nonzero", FillRule::kNonZero}});
  }

  Expected<Color8> colorField(const json& j, const std::string& path, const char* key) const {
    if (!j.contains(key)) return Color8{};
    return color(j[key], path + "/" + key);
  }

  Expected<Shape2d> shape(const json& j, const std::string& path) {
    if (!j.is_object()) return fail(path, "expected a shape object", j);
    int kinds = 0;
    for (const char* k : {"line", "polygon", "fill", "tessellate"}) kinds += j.contains(k) ? 1 : 0;
    if (kinds != 1)
      return fail(path, "expected exactly one of the keys line, polygon, fill, tessellate");
    auto c = colorField(j, path, "color");
    if (!c) return c.status();

    if (j.contains("line")) {
      TESSERA_TRY(checkKeys(j, path, {"line", "algorithm", "color"}));
      LineShape2d s;
      s.color = *c;
      if (j.contains("algorithm")) {
        auto a = choice<LineAlgorithm>(j["algorithm"], path + "/algorithm",
                                       {{"bresenham", LineAlgorithm::kBresenham},
                                        {"dda", LineAlgorithm::kDda},
                                        {"equation", LineAlgorithm::kEquation},
                                        {"wu", LineAlgorithm::kWu},
                                        {"area", LineAlgorithm::kArea}});
        if (!a) return a.status();
        s.algorithm = *a;
      }
      const json& l = j["line"];
      if (!l.is_array() || l.size() != 4)
        return fail(path + "/line", "expected [x0, y0, x1, y1]", l);
      const bool integral =
          s.algorithm != LineAlgorithm::kWu && s.algorithm != LineAlgorithm::kArea;
      double v[4];
      for (size_t i = 0; i < 4; ++i) {
        const std::string p = fmt::format("{}/line/{}", path, i);
        if (integral) {
          auto k = integer(l[i], p, -kMaxLineCoordinate, kMaxLineCoordinate);
          if (!k) return k.status();
          v[i] = double(*k);
        } else {
          auto x = number(l[i], p, kMaxLineCoordinate);
          if (!x) return x.status();
          v[i] = *x;
        }
      }
      s.a = {v[0], v[1]};
      s.b = {v[2], v[3]};
      return Shape2d(s);
    }

    if (j.contains("polygon")) {
      TESSERA_TRY(checkKeys(j, path, {"polygon", "rule", "color"}));
      PolygonShape2d s;
      s.color = *c;
      auto r = rule(j, path);
      if (!r) return r.status();
      s.rule = *r;
      auto cs = contours(j["polygon"], path + "/polygon");
      if (!cs) return cs.status();
      s.contours = std::move(*cs);
      return Shape2d(std::move(s));
    }

    if (j.contains("fill")) {
      TESSERA_TRY(checkKeys(j, path, {"fill", "color", "connectivity", "boundary"}));
      FillShape2d s;
      s.color = *c;
      const json& f = j["fill"];
      if (!f.is_array() || f.size() != 2) return fail(path + "/fill", "expected [x, y]", f);
      auto x = integer(f[0], path + "/fill/0", -kMaxLineCoordinate, kMaxLineCoordinate);
      if (!x) return x.status();
      auto y = integer(f[1], path + "/fill/1", -kMaxLineCoordinate, kMaxLineCoordinate);
      if (!y) return y.status();
      s.seed = {int32_t(*x), int32_t(*y)};
      if (j.contains("connectivity")) {
        const json& k = j["connectivity"];
        if (k != 4 && k != 8) return fail(path + "/connectivity", "expected 4 or 8", k);
        s.connectivity = k == 8 ? Connectivity::k8 : Connectivity::k4;
      }
      if (j.contains("boundary")) {
        auto b = color(j["boundary"], path + "/boundary");
        if (!b) return b.status();
        s.boundary = *b;
      }
      return Shape2d(s);
    }

    TESSERA_TRY(checkKeys(j, path, {"tessellate", "rule", "color", "edges", "edge_color"}));
    TessellateShape2d s;
    s.color = *c;
    auto r = rule(j, path);
    if (!r) return r.status();
    s.rule = *r;
    auto cs = contours(j["tessellate"], path + "/tessellate");
    if (!cs) return cs.status();
    s.contours = std::move(*cs);
    if (j.contains("edges")) {
      if (!j["edges"].is_boolean())
        return fail(path + "/edges", "expected true or false", j["edges"]);
      s.edges = j["edges"].get<bool>();
    }
    auto ec = colorField(j, path, "edge_color");
    if (!ec) return ec.status();
    s.edge_color = *ec;
    return Shape2d(std::move(s));
  }

  const std::string& name_;
  const Draw2dLimits& limits_;
  uint64_t vertices_ = 0;
};

// Work units, about a nanosecond each (measured at -O2 on one core): a step of an integer
// line, of Wu's and of the area line; a crossing of the scanline fill, times log2 of the edge
// count for the sort; a pixel painted by a span; a pixel of a flood fill; an edge visit of the
// tessellation sweep.
constexpr uint64_t kLineStep = 8, kWuStep = 50, kAreaStep = 400;
constexpr uint64_t kCrossing = 8, kSpanPixel = 2, kFloodPixel = 4, kSweepVisit = 25;

// Upper bound of a line's cost: its steps, at most the image's longer side once clipped.
uint64_t lineCost(Vec2d a, Vec2d b, LineAlgorithm algorithm, const Image& image) {
  const double steps = std::max(std::abs(b.x - a.x), std::abs(b.y - a.y)) + 2;
  const double side = double(std::max(image.width, image.height)) + 2;
  const uint64_t per_step = algorithm == LineAlgorithm::kArea ? kAreaStep
                            : algorithm == LineAlgorithm::kWu ? kWuStep
                                                              : kLineStep;
  return uint64_t(std::min(steps, side)) * per_step;
}

// Upper bound of a scanline fill's cost: the rows each edge is active on (clipped to the image)
// with the sort's log factor, plus the clipped bounding box painted.
uint64_t polygonCost(std::span<const Contour2d> contours, const Image& image) {
  const double w = image.width, h = image.height;
  uint64_t edges = 0, crossings = uint64_t(h);
  double x0 = w, x1 = 0, y0 = h, y1 = 0;
  for (const Contour2d& c : contours) {
    for (size_t i = 0; i < c.size(); ++i) {
      const Vec2d p = c[i], q = c[i + 1 == c.size() ? 0 : i + 1];
      const double lo = std::clamp(std::min(p.y, q.y), 0.0, h);
      const double hi = std::clamp(std::max(p.y, q.y), 0.0, h);
      crossings += uint64_t(hi - lo) + 2;
      ++edges;
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  }
  const uint64_t log_edges = uint64_t(std::bit_width(edges + 2));
  uint64_t cost = crossings * kCrossing * log_edges;
  const double bw = std::clamp(x1, 0.0, w) - std::clamp(x0, 0.0, w);
  const double bh = std::clamp(y1, 0.0, h) - std::clamp(y0, 0.0, h);
  if (bw > 0 && bh > 0) cost += uint64_t((bw + 1) * (bh + 1)) * kSpanPixel;
  return cost;
}

class Renderer {
 public:
  Renderer(Image& image, const std::string& name, const Draw2dLimits& limits)
      : image_(image), name_(name), limits_(limits) {}

  Status draw(const Shape2d& shape, const std::string& path) {
    path_ = &path;
    return std::visit([&](const auto& s) { return drawOne(s); }, shape);
  }

 private:
  Status charge(uint64_t cost) {
    if (cost > limits_.max_work || work_ > limits_.max_work - cost)
      return Status::errorf("{}: {}: the drawing needs more than {} operations (the work limit)",
                            name_, *path_, limits_.max_work);
    work_ += cost;
    return Status::ok();
  }

  Status drawOne(const LineShape2d& s) {
    TESSERA_TRY(charge(lineCost(s.a, s.b, s.algorithm, image_)));
    drawLine(image_, s.a, s.b, s.algorithm, s.color);
    return Status::ok();
  }

  Status drawOne(const PolygonShape2d& s) {
    TESSERA_TRY(charge(polygonCost(s.contours, image_)));
    fillPolygon(image_, s.contours, s.rule, s.color);
    return Status::ok();
  }

  // A fill is bounded by the image (a few operations a pixel), so it is charged after the fact.
  Status drawOne(const FillShape2d& s) {
    TESSERA_TRY(charge(1));
    const size_t painted = s.boundary
                               ? boundaryFill(image_, s.seed, s.color, *s.boundary, s.connectivity)
                               : floodFill(image_, s.seed, s.color, s.connectivity);
    work_ += kFloodPixel * uint64_t(painted);
    return Status::ok();
  }

  Status drawOne(const TessellateShape2d& s) {
    TESSERA_TRY(charge(1));
    std::vector<Triangle2d> triangles;
    TessellateOptions options;
    options.max_work = std::max<uint64_t>((limits_.max_work - work_) / kSweepVisit, 1);
    TessellateStats stats;
    if (Status st = tessellate(s.contours, s.rule, triangles, options, &stats); !st)
      return Status::errorf("{}: {}: {}", name_, *path_, st.message());
    work_ += stats.work * kSweepVisit;
    // The triangles do not overlap and are counter-clockwise: filled together under the
    // non-zero rule they give their union (shared edges cancel).
    std::vector<Contour2d> pieces;
    pieces.reserve(triangles.size());
    for (const Triangle2d& t : triangles) pieces.push_back({t.a, t.b, t.c});
    TESSERA_TRY(charge(polygonCost(pieces, image_)));
    fillPolygon(image_, pieces, FillRule::kNonZero, s.color);
    if (!s.edges) return Status::ok();
    // Outlines between the pixels that hold the corners.
    auto pixel = [](Vec2d p) { return Vec2d{std::floor(p.x), std::floor(p.y)}; };
    uint64_t cost = 0;
    for (const Triangle2d& t : triangles)
      for (auto [p, q] : {std::pair{t.a, t.b}, std::pair{t.b, t.c}, std::pair{t.c, t.a}})
        cost += lineCost(pixel(p), pixel(q), LineAlgorithm::kBresenham, image_);
    TESSERA_TRY(charge(cost));
    for (const Triangle2d& t : triangles)
      for (auto [p, q] : {std::pair{t.a, t.b}, std::pair{t.b, t.c}, std::pair{t.c, t.a}})
        drawLine(image_, pixel(p), pixel(q), LineAlgorithm::kBresenham, s.edge_color);
    return Status::ok();
  }

  Image& image_;
  const std::string& name_;
  const Draw2dLimits& limits_;
  const std::string* path_ = nullptr;
  uint64_t work_ = 0;
};

}  // namespace

Expected<Drawing2d> parseDrawing2d(std::string_view text, const std::string& name,
                                   const Draw2dLimits& limits) {
  auto parsed = detail::parseJsonDocument(text, name);
  if (!parsed) return parsed.status();
  const json& doc = *parsed;
  try {
    Parser p(name, limits);
    return p.document(doc);
  } catch (const std::exception& e) {  // nlohmann type errors: a guard, the checks come first
    return Status::errorf("{}: {}", name, e.what());
  }
}

Expected<Drawing2d> readDrawing2d(const std::string& path, const Draw2dLimits& limits) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > limits.max_file_bytes)
    return Status::errorf("{}: {} bytes, more than the limit of {}", path, size,
                          limits.max_file_bytes);
  auto bytes = io::readFileBytes(path);
  if (!bytes) return bytes.status();
  return parseDrawing2d(
      std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()), path, limits);
}

Status renderDrawing2d(Image& image, const Drawing2d& drawing, const std::string& name,
                       const Draw2dLimits& limits) {
  Renderer r(image, name, limits);
  for (size_t i = 0; i < drawing.shapes.size(); ++i) {
    const std::string path = i < drawing.paths.size() ? drawing.paths[i] : fmt::format("/{}", i);
    TESSERA_TRY(r.draw(drawing.shapes[i], path));
  }
  return Status::ok();
}

}  // namespace tessera
