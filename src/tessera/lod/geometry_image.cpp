// Geometry images, chart atlases and their sources — seed 001 §3.1 (geometry images), §4.1
// (smooth multi-chart atlas, charts sampled alike along shared borders). See geometry_image.h.
#include "tessera/lod/geometry_image.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <string_view>

namespace tessera {

namespace {

constexpr double kPi = std::numbers::pi;

// ---- Bounded file reading ----

// The whole file, refused before reading when it is larger than `max_bytes` (a height map of
// at most max_samples samples cannot need more).
Expected<std::vector<uint8_t>> readBoundedFile(const std::string& path, uint64_t max_bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::errorf("{}: cannot open: {}", path, std::strerror(errno));
  std::vector<uint8_t> bytes;
  uint8_t chunk[1 << 16];
  bool too_big = false;
  for (;;) {
    const size_t got = std::fread(chunk, 1, sizeof chunk, f);
    if (bytes.size() + got > max_bytes) {
      too_big = true;
      break;
    }
    bytes.insert(bytes.end(), chunk, chunk + got);
    if (got < sizeof chunk) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (too_big)
    return Status::errorf("{}: the file is larger than the {} bytes a height map can need", path,
                          max_bytes);
  if (failed) return Status::errorf("{}: cannot read: {}", path, std::strerror(err));
  return bytes;
}

// A byte for a message: printable as itself, otherwise as \xNN.
std::string showByte(uint8_t c) {
  if (c >= 0x20 && c < 0x7f) return std::string(1, char(c));
  return fmt::format("\\x{:02x}", c);
}

bool isSpace(uint8_t c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// ---- PGM ----

// Skips whitespace and '#' comments (to the end of the line) between header fields.
void skipPgmSpace(std::span<const uint8_t> d, size_t& pos) {
  while (pos < d.size()) {
    if (isSpace(d[pos])) {
      ++pos;
    } else if (d[pos] == '#') {
      while (pos < d.size() && d[pos] != '\n' && d[pos] != '\r') ++pos;
    } else {
      break;
    }
  }
}

Status readPgmNumber(std::span<const uint8_t> d, size_t& pos, const std::string& name,
                     const char* field, uint64_t max, uint64_t& out) {
  skipPgmSpace(d, pos);
  if (pos >= d.size())
    return Status::errorf("{}: byte {}: the file ends before the {}", name, pos, field);
  if (d[pos] < '0' || d[pos] > '9')
    return Status::errorf("{}: byte {}: the {} is not a decimal number (found '{}')", name, pos,
                          field, showByte(d[pos]));
  const size_t start = pos;
  uint64_t v = 0;
  while (pos < d.size() && d[pos] >= '0' && d[pos] <= '9') {
    v = v * 10 + uint64_t(d[pos] - '0');
    if (v > max)
      return Status::errorf("{}: byte {}: the {} is larger than {}", name, start, field, max);
    ++pos;
  }
  out = v;
  return Status::ok();
}

// ---- Hashing for the generator ----

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// r ∈ [−1, 1) from (seed, x, y): 53 hashed bits.
double hashedUnit(uint64_t seed, int x, int y) {
  const uint64_t h = splitmix64(splitmix64(seed ^ 0x5bd1e995u) ^
                                (uint64_t(uint32_t(x)) << 32 | uint64_t(uint32_t(y))));
  return double(h >> 11) * 0x1.0p-52 - 1.0;
}

// ---- Chart sides ----

Vec3f sidePoint(const Chart& c, int side, int t) {
  const int n = c.size;
  switch (side) {
    case kSideBottom:
      return c.positions[size_t(t)];
    case kSideRight:
      return c.positions[size_t(t) * n + (n - 1)];
    case kSideTop:
      return c.positions[size_t(n - 1) * n + t];
    default:
      return c.positions[size_t(t) * n];
  }
}

bool sidesMatch(const Chart& a, int sa, const Chart& b, int sb, bool reversed, float tol) {
  const int n = a.size;
  const double tol2 = double(tol) * tol;
  for (int t = 0; t < n; ++t) {
    const Vec3f p = sidePoint(a, sa, t), q = sidePoint(b, sb, reversed ? n - 1 - t : t);
    const double dx = double(p.x) - q.x, dy = double(p.y) - q.y, dz = double(p.z) - q.z;
    if (dx * dx + dy * dy + dz * dz > tol2) return false;
  }
  return true;
}

const char* sideName(int side) {
  static const char* names[4] = {"bottom", "right", "top", "left"};
  return side >= 0 && side < 4 ? names[side] : "?";
}

}  // namespace

// ---- Height maps ----

bool isPowerOfTwoPlusOne(int64_t n) {
  if (n < 3) return false;
  const int64_t m = n - 1;
  return (m & (m - 1)) == 0;
}

Expected<HeightMap> diamondSquare(int size, uint64_t seed, double roughness) {
  if (!isPowerOfTwoPlusOne(size) || size > kMaxChartSize)
    return Status::errorf("diamondSquare: size {} is not 2^m + 1 in [3, {}]", size, kMaxChartSize);
  if (!(roughness > 0 && roughness < 1))
    return Status::errorf("diamondSquare: roughness {} is not in (0, 1)", roughness);
  const int n = size;
  std::vector<double> h(size_t(n) * n, 0.0);
  auto at = [&](int x, int y) -> double& { return h[size_t(y) * n + x]; };
  at(0, 0) = hashedUnit(seed, 0, 0);
  at(n - 1, 0) = hashedUnit(seed, n - 1, 0);
  at(0, n - 1) = hashedUnit(seed, 0, n - 1);
  at(n - 1, n - 1) = hashedUnit(seed, n - 1, n - 1);
  double amplitude = 1;
  for (int step = n - 1; step > 1; step /= 2) {
    const int half = step / 2;
    // Square step: the centre of every square gets the mean of its corners.
    for (int y = half; y < n; y += step)
      for (int x = half; x < n; x += step)
        at(x, y) = (at(x - half, y - half) + at(x + half, y - half) + at(x - half, y + half) +
                    at(x + half, y + half)) /
                       4 +
                   amplitude * hashedUnit(seed, x, y);
    // Diamond step: every edge midpoint the mean of its (up to four) diamond neighbours.
    for (int y = 0; y < n; y += half)
      for (int x = (y / half) % 2 == 0 ? half : 0; x < n; x += step) {
        double sum = 0;
        int count = 0;
        if (x >= half) sum += at(x - half, y), ++count;
        if (x + half < n) sum += at(x + half, y), ++count;
        if (y >= half) sum += at(x, y - half), ++count;
        if (y + half < n) sum += at(x, y + half), ++count;
        at(x, y) = sum / count + amplitude * hashedUnit(seed, x, y);
      }
    amplitude *= roughness;
  }
  const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
  const double low = *lo, range = *hi - *lo;
  HeightMap map;
  map.width = map.height = n;
  map.values.resize(h.size());
  for (size_t i = 0; i < h.size(); ++i)
    map.values[i] = range > 0 ? float((h[i] - low) / range) : 0.0f;
  return map;
}

HeightMap resampleHeightMap(const HeightMap& map, int width, int height) {
  TESSERA_ASSERT(map.width >= 1 && map.height >= 1 && width >= 1 && height >= 1,
                 "resampleHeightMap: empty map or target");
  HeightMap out;
  out.width = width;
  out.height = height;
  out.values.resize(size_t(width) * height);
  const double sx = width > 1 ? double(map.width - 1) / (width - 1) : 0;
  const double sy = height > 1 ? double(map.height - 1) / (height - 1) : 0;
  for (int y = 0; y < height; ++y) {
    const double fy = y * sy;
    const int y0 = std::min(int(fy), map.height - 1), y1 = std::min(y0 + 1, map.height - 1);
    const double ty = fy - y0;
    for (int x = 0; x < width; ++x) {
      const double fx = x * sx;
      const int x0 = std::min(int(fx), map.width - 1), x1 = std::min(x0 + 1, map.width - 1);
      const double tx = fx - x0;
      const double a = map.at(x0, y0) + (map.at(x1, y0) - double(map.at(x0, y0))) * tx;
      const double b = map.at(x0, y1) + (map.at(x1, y1) - double(map.at(x0, y1))) * tx;
      out.values[size_t(y) * width + x] = float(a + (b - a) * ty);
    }
  }
  const double stretch = width > 1 ? double(map.width - 1) / (width - 1) : 1;
  out.cell_size = map.cell_size * stretch;
  return out;
}

Expected<HeightMap> readPgm(std::span<const uint8_t> d, const std::string& name,
                            int64_t max_samples) {
  if (d.size() < 2 || d[0] != 'P' || d[1] != '5') {
    std::string found;
    for (size_t i = 0; i < std::min<size_t>(d.size(), 2); ++i) found += showByte(d[i]);
    if (d.size() >= 2 && d[0] == 'P' && d[1] == '2')
      return Status::errorf("{}: byte 0: an ASCII PGM ('P2'); only binary PGM ('P5') is read",
                            name);
    return Status::errorf("{}: byte 0: not a binary PGM file (expected 'P5', found '{}')", name,
                          found);
  }
  size_t pos = 2;
  if (pos < d.size() && !isSpace(d[pos]) && d[pos] != '#')
    return Status::errorf("{}: byte 2: expected whitespace after 'P5', found '{}'", name,
                          showByte(d[pos]));
  uint64_t width = 0, height = 0, maxval = 0;
  const uint64_t kMaxSide = 1u << 20;
  TESSERA_TRY(readPgmNumber(d, pos, name, "width", kMaxSide, width));
  const size_t height_pos = pos;
  TESSERA_TRY(readPgmNumber(d, pos, name, "height", kMaxSide, height));
  const size_t maxval_pos = pos;
  TESSERA_TRY(readPgmNumber(d, pos, name, "maxval", 65535, maxval));
  if (width == 0 || height == 0)
    return Status::errorf("{}: byte {}: the image is {}x{}; both sides must be at least 1", name,
                          height_pos, width, height);
  if (maxval == 0)
    return Status::errorf("{}: byte {}: maxval is 0 (want 1 … 65535)", name, maxval_pos);
  if (int64_t(width * height) > max_samples)
    return Status::errorf("{}: byte {}: {}x{} is {} samples, more than the limit of {}", name,
                          height_pos, width, height, width * height, max_samples);
  if (pos >= d.size())
    return Status::errorf("{}: byte {}: the file ends after the header (no raster)", name, pos);
  if (!isSpace(d[pos]))
    return Status::errorf("{}: byte {}: expected one whitespace byte after maxval, found '{}'",
                          name, pos, showByte(d[pos]));
  ++pos;
  const uint64_t bytes_per_sample = maxval < 256 ? 1 : 2;
  const uint64_t need = width * height * bytes_per_sample;
  const uint64_t have = d.size() - pos;
  if (need > have)
    return Status::errorf(
        "{}: byte {}: truncated raster: {}x{} samples of {} byte{} need {} bytes, the file has {}",
        name, pos, width, height, bytes_per_sample, bytes_per_sample == 1 ? "" : "s", need, have);
  HeightMap map;
  map.width = int(width);
  map.height = int(height);
  map.values.resize(size_t(width * height));
  const uint8_t* p = d.data() + pos;
  for (size_t i = 0; i < map.values.size(); ++i) {
    const uint32_t v =
        bytes_per_sample == 1 ? p[i] : (uint32_t(p[2 * i]) << 8 | uint32_t(p[2 * i + 1]));
    if (v > maxval)
      return Status::errorf("{}: byte {}: sample ({}, {}) is {}, above maxval {}", name,
                            pos + i * bytes_per_sample, i % width, i / width, v, maxval);
    map.values[i] = float(v) / float(maxval);  // correctly rounded, 1 at maxval
  }
  return map;
}

Expected<HeightMap> readPgmFile(const std::string& path, int64_t max_samples) {
  auto bytes = readBoundedFile(path, uint64_t(max_samples) * 2 + (1u << 20));
  if (!bytes) return bytes.status();
  return readPgm(*bytes, path, max_samples);
}

std::vector<uint8_t> encodePgm(const HeightMap& map, int maxval) {
  TESSERA_ASSERT(maxval >= 1 && maxval <= 65535, "encodePgm: maxval out of 1 … 65535");
  const std::string header = fmt::format("P5\n{} {}\n{}\n", map.width, map.height, maxval);
  std::vector<uint8_t> out(header.begin(), header.end());
  const bool wide = maxval > 255;
  out.reserve(out.size() + map.values.size() * (wide ? 2 : 1));
  for (float f : map.values) {
    const double c = std::isfinite(f) ? std::clamp(double(f), 0.0, 1.0) : 0.0;
    const uint32_t v = uint32_t(std::lround(c * maxval));
    if (wide) out.push_back(uint8_t(v >> 8));
    out.push_back(uint8_t(v & 0xff));
  }
  return out;
}

// ---- ESRI ASCII grid ----

namespace {

struct TextCursor {
  std::span<const uint8_t> d;
  size_t pos = 0;
  int line = 1;

  void skipSpace() {
    while (pos < d.size() && isSpace(d[pos])) {
      if (d[pos] == '\n') ++line;
      ++pos;
    }
  }
  // The next whitespace-delimited token (empty at the end).
  std::string_view token() {
    skipSpace();
    const size_t start = pos;
    while (pos < d.size() && !isSpace(d[pos])) ++pos;
    return {reinterpret_cast<const char*>(d.data()) + start, pos - start};
  }
  std::string_view peekToken() {
    TextCursor copy = *this;
    return copy.token();
  }
};

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = char(std::tolower(uint8_t(c)));
  return r;
}

bool parseDouble(std::string_view s, double& out) {
  if (s.empty()) return false;
  const char* first = s.data();
  if (*first == '+') ++first;  // from_chars refuses a leading '+'
  const auto r = std::from_chars(first, s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string shortToken(std::string_view s) {
  std::string r;
  for (char c : s.substr(0, 40)) r += showByte(uint8_t(c));
  return s.size() > 40 ? r + "…" : r;
}

}  // namespace

Expected<HeightMap> readAsciiGrid(std::span<const uint8_t> data, const std::string& name,
                                  int64_t max_samples) {
  TextCursor cur{data};
  double ncols = -1, nrows = -1, cellsize = -1, nodata = 0;
  bool has_nodata = false;
  // Header: `key value` pairs while the next token starts with a letter.
  for (;;) {
    const std::string_view key = cur.peekToken();
    if (key.empty() || !std::isalpha(uint8_t(key[0]))) break;
    cur.token();
    const int line = cur.line;
    const std::string k = lower(key);
    const std::string_view value = cur.token();
    double v = 0;
    if (!parseDouble(value, v) || !std::isfinite(v))
      return Status::errorf("{}:{}: {} wants a number, not '{}'", name, line, k, shortToken(value));
    if (k == "ncols") {
      ncols = v;
    } else if (k == "nrows") {
      nrows = v;
    } else if (k == "cellsize") {
      cellsize = v;
    } else if (k == "nodata_value") {
      nodata = v;
      has_nodata = true;
    } else if (k != "xllcorner" && k != "xllcenter" && k != "yllcorner" && k != "yllcenter") {
      return Status::errorf("{}:{}: unknown header field '{}'", name, line, shortToken(key));
    }
  }
  if (ncols < 0 || nrows < 0 || cellsize < 0)
    return Status::errorf("{}:{}: the header needs ncols, nrows and cellsize", name, cur.line);
  if (ncols != std::floor(ncols) || nrows != std::floor(nrows) || ncols < 1 || nrows < 1 ||
      ncols > (1 << 20) || nrows > (1 << 20))
    return Status::errorf("{}: ncols {} and nrows {} must be whole numbers in [1, {}]", name, ncols,
                          nrows, 1 << 20);
  if (!(cellsize > 0)) return Status::errorf("{}: cellsize {} must be positive", name, cellsize);
  const int64_t count = int64_t(ncols) * int64_t(nrows);
  if (count > max_samples)
    return Status::errorf("{}: {}x{} is {} samples, more than the limit of {}", name, ncols, nrows,
                          count, max_samples);
  // Every value takes at least one character and one separator (the last none).
  const int64_t remaining = int64_t(data.size() - cur.pos);
  if (count > (remaining + 1) / 2)
    return Status::errorf("{}:{}: {} values announced but only {} bytes follow the header", name,
                          cur.line, count, remaining);
  HeightMap map;
  map.width = int(ncols);
  map.height = int(nrows);
  map.cell_size = cellsize;
  map.values.resize(size_t(count));
  double low = std::numeric_limits<double>::infinity();
  std::vector<uint8_t> missing;
  if (has_nodata) missing.assign(size_t(count), 0);
  for (int64_t i = 0; i < count; ++i) {
    const std::string_view t = cur.token();
    if (t.empty())
      return Status::errorf("{}:{}: the file ends after {} of {} values", name, cur.line, i, count);
    double v = 0;
    if (!parseDouble(t, v) || !std::isfinite(v))
      return Status::errorf("{}:{}: value {} ('{}') is not a finite number", name, cur.line, i,
                            shortToken(t));
    if (has_nodata && v == nodata) {
      missing[size_t(i)] = 1;
      continue;
    }
    if (std::abs(v) > double(std::numeric_limits<float>::max()))
      return Status::errorf("{}:{}: value {} ({}) does not fit a float", name, cur.line, i, v);
    map.values[size_t(i)] = float(v);
    low = std::min(low, v);
  }
  if (!cur.token().empty())
    return Status::errorf("{}:{}: more than nrows · ncols = {} values", name, cur.line, count);
  if (has_nodata) {
    if (!std::isfinite(low)) return Status::errorf("{}: every value is NODATA", name);
    for (size_t i = 0; i < missing.size(); ++i)
      if (missing[i]) map.values[i] = float(low);
  }
  return map;
}

Expected<HeightMap> readHeightMapFile(const std::string& path, int64_t max_samples) {
  // An ASCII grid value may be long ("-1234.5678"); 32 bytes per sample is generous.
  const uint64_t max_bytes = std::min<uint64_t>(uint64_t(max_samples) * 32, uint64_t(1) << 31);
  auto bytes = readBoundedFile(path, max_bytes);
  if (!bytes) return bytes.status();
  const std::vector<uint8_t>& d = *bytes;
  if (d.size() >= 2 && d[0] == 'P' && (d[1] == '5' || d[1] == '2'))
    return readPgm(d, path, max_samples);
  size_t i = 0;
  while (i < d.size() && isSpace(d[i])) ++i;
  if (d.size() - i >= 5 &&
      lower(std::string_view(reinterpret_cast<const char*>(&d[i]), 5)) == "ncols")
    return readAsciiGrid(d, path, max_samples);
  return Status::errorf(
      "{}: not a height map: neither a binary PGM ('P5') nor an ESRI ASCII grid ('ncols …')", path);
}

// ---- Geometry images ----

size_t GeometryImage::sampleCount() const {
  size_t n = 0;
  for (const Chart& c : charts) n += c.positions.size();
  return n;
}

Status validateGeometryImage(const GeometryImage& image) {
  if (image.charts.empty()) return Status::error("geometry image: no charts");
  if (image.charts.size() > size_t(kMaxCharts))
    return Status::errorf("geometry image: {} charts, more than {}", image.charts.size(),
                          kMaxCharts);
  int64_t total = 0;
  for (size_t c = 0; c < image.charts.size(); ++c) {
    const Chart& ch = image.charts[c];
    if (!isPowerOfTwoPlusOne(ch.size) || ch.size > kMaxChartSize)
      return Status::errorf("geometry image: chart {}: size {} is not 2^m + 1 in [3, {}]", c,
                            ch.size, kMaxChartSize);
    total += int64_t(ch.size) * ch.size;
    if (total > kMaxAtlasSamples)
      return Status::errorf("geometry image: more than {} samples in all charts", kMaxAtlasSamples);
    const size_t n2 = size_t(ch.size) * ch.size;
    if (ch.positions.size() != n2)
      return Status::errorf("geometry image: chart {}: {} positions for {}x{} samples", c,
                            ch.positions.size(), ch.size, ch.size);
    if (!ch.normals.empty() && ch.normals.size() != n2)
      return Status::errorf("geometry image: chart {}: {} normals for {}x{} samples", c,
                            ch.normals.size(), ch.size, ch.size);
    for (size_t i = 0; i < n2; ++i) {
      const Vec3f& p = ch.positions[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        return Status::errorf("geometry image: chart {}: sample ({}, {}) is not finite", c,
                              i % ch.size, i / ch.size);
    }
  }
  if (image.links.empty()) return Status::ok();
  if (image.links.size() != image.charts.size())
    return Status::errorf("geometry image: {} link entries for {} charts", image.links.size(),
                          image.charts.size());
  for (size_t c = 0; c < image.links.size(); ++c)
    for (int e = 0; e < 4; ++e) {
      const ChartLink& l = image.links[c][e];
      if (!l.linked()) continue;
      if (size_t(l.chart) >= image.charts.size() || l.side > 3)
        return Status::errorf(
            "geometry image: chart {} {} side: link to chart {} side {} is out of range", c,
            sideName(e), l.chart, int(l.side));
      if (size_t(l.chart) == c && l.side == e)
        return Status::errorf("geometry image: chart {} {} side is linked to itself", c,
                              sideName(e));
      if (image.charts[size_t(l.chart)].size != image.charts[c].size)
        return Status::errorf(
            "geometry image: chart {} {} side (size {}) is linked to chart {} (size {}); linked "
            "charts must have the same size",
            c, sideName(e), image.charts[c].size, l.chart, image.charts[size_t(l.chart)].size);
      const ChartLink& back = image.links[size_t(l.chart)][l.side];
      if (back != ChartLink{int32_t(c), uint8_t(e), l.reversed})
        return Status::errorf(
            "geometry image: chart {} {} side is linked to chart {} {} side, which does not link "
            "back the same way",
            c, sideName(e), l.chart, sideName(l.side));
    }
  return Status::ok();
}

void computeChartNormals(Chart& chart) {
  const int n = chart.size;
  chart.normals.assign(size_t(n) * n, Vec3f{0, 0, 0});
  auto p = [&](int u, int v) {
    const Vec3f& q = chart.positions[size_t(v) * n + u];
    return Vec3d{q.x, q.y, q.z};
  };
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const Vec3d du = p(std::min(u + 1, n - 1), v) - p(std::max(u - 1, 0), v);
      const Vec3d dv = p(u, std::min(v + 1, n - 1)) - p(u, std::max(v - 1, 0));
      const Vec3d c = normalize(cross(du, dv));
      chart.normals[size_t(v) * n + u] = {float(c.x), float(c.y), float(c.z)};
    }
}

Status linkChartsByPosition(GeometryImage& image, float tolerance) {
  const size_t nc = image.charts.size();
  if (image.links.size() != nc) image.links.assign(nc, {});
  struct Match {
    uint32_t side;  // c·4 + e
    bool reversed;
  };
  std::vector<std::vector<Match>> matches(nc * 4);
  for (size_t a = 0; a < nc * 4; ++a) {
    const size_t ca = a / 4;
    const int ea = int(a % 4);
    if (image.links[ca][ea].linked()) continue;
    for (size_t b = a + 1; b < nc * 4; ++b) {
      const size_t cb = b / 4;
      const int eb = int(b % 4);
      if (image.links[cb][eb].linked()) continue;
      const Chart& A = image.charts[ca];
      const Chart& B = image.charts[cb];
      if (A.size != B.size || A.positions.size() != size_t(A.size) * A.size ||
          B.positions.size() != size_t(B.size) * B.size)
        continue;
      for (bool rev : {false, true})
        if (sidesMatch(A, ea, B, eb, rev, tolerance)) {
          matches[a].push_back({uint32_t(b), rev});
          matches[b].push_back({uint32_t(a), rev});
        }
    }
  }
  for (size_t a = 0; a < nc * 4; ++a) {
    if (matches[a].size() > 1)
      return Status::errorf(
          "linkChartsByPosition: chart {} {} side matches {} sides (a degenerate side?)", a / 4,
          sideName(int(a % 4)), matches[a].size());
    if (matches[a].size() == 1) {
      const Match& m = matches[a][0];
      image.links[a / 4][a % 4] = {int32_t(m.side / 4), uint8_t(m.side % 4), m.reversed};
    }
  }
  return Status::ok();
}

GeometryImage mergeGeometryImages(std::span<const GeometryImage> parts) {
  struct Entry {
    size_t part, chart;
    int size;
  };
  std::vector<Entry> entries;
  for (size_t p = 0; p < parts.size(); ++p)
    for (size_t c = 0; c < parts[p].charts.size(); ++c)
      entries.push_back({p, c, parts[p].charts[c].size});
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.size > b.size; });
  std::vector<std::vector<int32_t>> index(parts.size());
  for (size_t p = 0; p < parts.size(); ++p) index[p].assign(parts[p].charts.size(), -1);
  for (size_t i = 0; i < entries.size(); ++i) index[entries[i].part][entries[i].chart] = int32_t(i);
  GeometryImage out;
  out.charts.reserve(entries.size());
  out.links.assign(entries.size(), {});
  for (size_t i = 0; i < entries.size(); ++i) {
    const GeometryImage& part = parts[entries[i].part];
    out.charts.push_back(part.charts[entries[i].chart]);
    if (part.links.size() != part.charts.size()) continue;
    for (int e = 0; e < 4; ++e) {
      ChartLink l = part.links[entries[i].chart][e];
      if (l.linked()) l.chart = index[entries[i].part][size_t(l.chart)];
      out.links[i][e] = l;
    }
  }
  return out;
}

Expected<Chart> sampleChart(int size, const ParametricSurface& surface) {
  if (!isPowerOfTwoPlusOne(size) || size > kMaxChartSize)
    return Status::errorf("sampleChart: size {} is not 2^m + 1 in [3, {}]", size, kMaxChartSize);
  Chart c;
  c.size = size;
  c.positions.resize(size_t(size) * size);
  c.normals.resize(size_t(size) * size);
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u)
      surface(double(u) / (size - 1), double(v) / (size - 1), c.positions[size_t(v) * size + u],
              c.normals[size_t(v) * size + u]);
  return c;
}

Expected<GeometryImage> heightFieldImage(const HeightMap& map, const HeightFieldOptions& o) {
  if (map.width != map.height || !isPowerOfTwoPlusOne(map.width) || map.width > kMaxChartSize)
    return Status::errorf(
        "height field: the map is {}x{}; it must be square with side 2^m + 1 in [3, {}] (e.g. "
        "257, 513, 1025)",
        map.width, map.height, kMaxChartSize);
  if (map.values.size() != size_t(map.width) * map.height)
    return Status::errorf("height field: {} values for {}x{} samples", map.values.size(), map.width,
                          map.height);
  if (!(o.spacing > 0) || !std::isfinite(o.spacing) || !std::isfinite(o.height_scale))
    return Status::errorf("height field: spacing {} must be positive and height scale {} finite",
                          o.spacing, o.height_scale);
  const int n = map.width;
  Chart c;
  c.size = n;
  c.positions.resize(size_t(n) * n);
  const double mid = (n - 1) / 2.0;
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u)
      c.positions[size_t(v) * n + u] = {float((u - mid) * o.spacing),
                                        float(double(map.at(u, v)) * o.height_scale),
                                        float((mid - v) * o.spacing)};
  computeChartNormals(c);
  GeometryImage image;
  image.charts.push_back(std::move(c));
  image.links.assign(1, {});
  return image;
}

Expected<GeometryImage> makeTerrain(const TerrainOptions& o) {
  if (!isPowerOfTwoPlusOne(o.size) || o.size > kMaxChartSize)
    return Status::errorf("terrain: size {} is not 2^m + 1 in [3, {}]", o.size, kMaxChartSize);
  HeightFieldOptions hf;
  hf.height_scale = o.height_scale > 0 ? o.height_scale : 0.15 * (o.size - 1);
  HeightMap map;
  if (o.heightmap.empty()) {
    auto g = diamondSquare(o.size, o.seed, o.roughness);
    if (!g) return g.status();
    map = std::move(*g);
  } else {
    auto r = readHeightMapFile(o.heightmap);
    if (!r) return r.status();
    map = std::move(*r);
    if (map.width != o.size || map.height != o.size) {
      const double cell = map.cell_size * (std::max(map.width, map.height) - 1) / (o.size - 1);
      map = resampleHeightMap(map, o.size, o.size);
      map.cell_size = cell;
    }
    if (map.cell_size > 0) {
      hf.spacing = map.cell_size;
      hf.height_scale = 1;
    }
  }
  return heightFieldImage(map, hf);
}

Expected<GeometryImage> makeCubeSphere(int size, float radius) {
  if (!isPowerOfTwoPlusOne(size) || size > kMaxChartSize ||
      int64_t(size) * size * 6 > kMaxAtlasSamples)
    return Status::errorf("cube-sphere: size {} is not 2^m + 1 in [3, {}]", size, kMaxChartSize);
  if (!(radius > 0) || !std::isfinite(radius))
    return Status::errorf("cube-sphere: radius {} must be positive", radius);
  // Face normal N and axes U (along u), V (along v) with U × V = N: outward winding.
  struct Face {
    Vec3d n, u, v;
  };
  const Face faces[6] = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                         {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                         {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
  GeometryImage image;
  for (const Face& f : faces) {
    auto chart = sampleChart(size, [&](double s, double t, Vec3f& p, Vec3f& nrm) {
      const double a = std::tan(kPi / 4 * (2 * s - 1)), b = std::tan(kPi / 4 * (2 * t - 1));
      const Vec3d q = normalize(f.n + f.u * a + f.v * b);
      p = {float(q.x * radius), float(q.y * radius), float(q.z * radius)};
      nrm = {float(q.x), float(q.y), float(q.z)};
    });
    if (!chart) return chart.status();
    image.charts.push_back(std::move(*chart));
  }
  TESSERA_TRY(linkChartsByPosition(image, radius * 1e-5f));
  for (const auto& l : image.links)
    for (const ChartLink& s : l)
      TESSERA_ASSERT(s.linked(), "cube-sphere: a face side found no neighbour");
  return image;
}

Expected<GeometryImage> makeTorus(int size, float major_radius, float minor_radius, int around,
                                  int tube) {
  if (!isPowerOfTwoPlusOne(size) || size > kMaxChartSize)
    return Status::errorf("torus: size {} is not 2^m + 1 in [3, {}]", size, kMaxChartSize);
  if (!(minor_radius > 0 && minor_radius < major_radius) || !std::isfinite(major_radius))
    return Status::errorf("torus: radii R = {}, r = {} need 0 < r < R", major_radius, minor_radius);
  if (around < 1 || tube < 1 || int64_t(around) * tube > kMaxCharts ||
      int64_t(around) * tube * size * size > kMaxAtlasSamples)
    return Status::errorf("torus: {} × {} charts of {}² samples is out of range", around, tube,
                          size);
  GeometryImage image;
  const int64_t cells = size - 1;
  for (int b = 0; b < tube; ++b)
    for (int a = 0; a < around; ++a) {
      Chart c;
      c.size = size;
      c.positions.resize(size_t(size) * size);
      c.normals.resize(size_t(size) * size);
      for (int v = 0; v < size; ++v)
        for (int u = 0; u < size; ++u) {
          // Integer numerators, so a side shared by two charts gets the same angles in both.
          const double theta = 2 * kPi * double(a * cells + u) / double(around * cells);
          const double phi = 2 * kPi * double(b * cells + v) / double(tube * cells);
          // z-up torus (outward ∂θ × ∂φ), turned to y-up by (x, y, z) → (x, z, −y).
          const double ring = major_radius + minor_radius * std::cos(phi);
          const Vec3d p{ring * std::cos(theta), ring * std::sin(theta),
                        minor_radius * std::sin(phi)};
          const Vec3d n{std::cos(theta) * std::cos(phi), std::sin(theta) * std::cos(phi),
                        std::sin(phi)};
          c.positions[size_t(v) * size + u] = {float(p.x), float(p.z), float(-p.y)};
          c.normals[size_t(v) * size + u] = {float(n.x), float(n.z), float(-n.y)};
        }
      image.charts.push_back(std::move(c));
    }
  TESSERA_TRY(linkChartsByPosition(image, (major_radius + minor_radius) * 1e-5f));
  for (const auto& l : image.links)
    for (const ChartLink& s : l)
      TESSERA_ASSERT(s.linked(), "torus: a chart side found no neighbour");
  return image;
}

}  // namespace tessera
