// The scanline rasterizer: exact coverage (ASCII cases drawn by hand, the top-left rule), agreement with a
// brute-force edge-function rasterizer, watertightness, and interpolation.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/scanline/scanline.h"

using namespace phong;
using phong::pipeline::ScreenVertex;
using phong::pipeline::Varyings;

namespace {

ScreenVertex at(double x, double y, glm::vec3 attr = glm::vec3(0.0f), float invW = 1.0f) {
  ScreenVertex v{};
  v.X = std::llround(x * 256.0);
  v.Y = std::llround(y * 256.0);
  v.x = static_cast<float>(v.X / 256.0);
  v.y = static_cast<float>(v.Y / 256.0);
  v.z = 0.5f;
  v.invW = invW;
  v.v = Varyings{attr, glm::vec3(0.0f), glm::vec3(0.0f)};
  return v;
}

ScreenVertex fixedAt(std::int64_t X, std::int64_t Y) {
  ScreenVertex v = at(0, 0);
  v.X = X;
  v.Y = Y;
  return v;
}

struct CoverageSink {
  int width, height;
  std::vector<int> count;
  std::vector<Varyings> attrs;
  CoverageSink(int w, int h) : width(w), height(h), count(w * h, 0), attrs(w * h) {}
  bool test(int, int, float) { return true; }
  void write(int x, int y, float, const Varyings& v) {
    ++count[y * width + x];
    attrs[y * width + x] = v;
  }
  std::string ascii() const {
    std::string s;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) s += count[y * width + x] == 0 ? '.' : (count[y * width + x] == 1 ? '#' : '2');
      s += '\n';
    }
    return s;
  }
};

std::string draw(std::vector<ScreenVertex> tris, int w, int h) {
  CoverageSink sink(w, h);
  for (std::size_t i = 0; i + 2 < tris.size(); i += 3)
    raster::rasterizeScanline(tris[i], tris[i + 1], tris[i + 2], Interpolation::Perspective, w, h, sink);
  return sink.ascii();
}

// The brute-force reference: test every pixel centre against the three edge functions with the top-left
// rule (written independently of the scanline code).
std::vector<int> edgeFunctionCoverage(ScreenVertex a, ScreenVertex b, ScreenVertex c, int w, int h) {
  std::vector<int> cov(w * h, 0);
  std::int64_t area = (b.X - a.X) * (c.Y - a.Y) - (c.X - a.X) * (b.Y - a.Y);
  if (area == 0) return cov;
  if (area < 0) std::swap(b, c);  // make the interior positive for every edge
  const ScreenVertex* v[3] = {&a, &b, &c};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::int64_t px = x * 256 + 128, py = y * 256 + 128;
      bool inside = true;
      for (int e = 0; e < 3 && inside; ++e) {
        const ScreenVertex& p = *v[e];
        const ScreenVertex& q = *v[(e + 1) % 3];
        const std::int64_t dX = q.X - p.X, dY = q.Y - p.Y;
        const std::int64_t E = dX * (py - p.Y) - dY * (px - p.X);
        const bool topLeft = (dY == 0 && dX > 0) || dY < 0;
        inside = E > 0 || (E == 0 && topLeft);
      }
      cov[y * w + x] = inside ? 1 : 0;
    }
  return cov;
}

}  // namespace

TEST(Scanline, AsciiTriangle) {
  // Right angle at (1,1); the hypotenuse x + y = 8 passes exactly through the centres with x + y = 7,
  // which lie on a right edge and are therefore not drawn.
  EXPECT_EQ(draw({at(1, 1), at(7, 1), at(1, 7)}, 8, 8),
            "........\n"
            ".#####..\n"
            ".####...\n"
            ".###....\n"
            ".##.....\n"
            ".#......\n"
            "........\n"
            "........\n");
}

TEST(Scanline, TopLeftRuleOnPixelCentres) {
  // Vertices on pixel centres: the top edge and the left edge are drawn, the hypotenuse is not.
  EXPECT_EQ(draw({at(0.5, 0.5), at(4.5, 0.5), at(0.5, 4.5)}, 6, 5),
            "####..\n"
            "###...\n"
            "##....\n"
            "#.....\n"
            "......\n");
  // The other half of the square: it gets exactly the centres the first one left out.
  EXPECT_EQ(draw({at(4.5, 0.5), at(4.5, 4.5), at(0.5, 4.5)}, 6, 5),
            "......\n"
            "...#..\n"
            "..##..\n"
            ".###..\n"
            "......\n");
  // Together: the square [0.5,4.5)², each pixel once (the right and bottom sides are not drawn).
  EXPECT_EQ(draw({at(0.5, 0.5), at(4.5, 0.5), at(0.5, 4.5), at(4.5, 0.5), at(4.5, 4.5), at(0.5, 4.5)}, 6, 5),
            "####..\n"
            "####..\n"
            "####..\n"
            "####..\n"
            "......\n");
}

TEST(Scanline, WindingDoesNotMatter) {
  EXPECT_EQ(draw({at(1, 1), at(7, 1), at(1, 7)}, 8, 8), draw({at(1, 1), at(1, 7), at(7, 1)}, 8, 8));
}

TEST(Scanline, DegenerateDrawsNothing) {
  EXPECT_EQ(draw({at(1, 1), at(4, 4), at(7, 7)}, 8, 8), draw({}, 8, 8));  // collinear
  EXPECT_EQ(draw({at(2, 2), at(2, 2), at(5, 6)}, 8, 8), draw({}, 8, 8));
}

TEST(Scanline, MatchesEdgeFunctionsOnRandomTriangles) {
  std::mt19937 rng(12345);
  const int w = 24, h = 20;
  int tested = 0;
  for (int i = 0; i < 4000; ++i) {
    // Half of the triangles have vertices on the pixel-centre grid or on pixel corners (many exact ties),
    // the other half anywhere on the 1/256 grid, some of them beyond the image.
    auto coord = [&](int extent) -> std::int64_t {
      if (i % 2 == 0) return (std::uniform_int_distribution<int>(-2, extent + 2)(rng)) * 128;
      return std::uniform_int_distribution<std::int64_t>(-512, extent * 256 + 512)(rng);
    };
    const ScreenVertex a = fixedAt(coord(w), coord(h)), b = fixedAt(coord(w), coord(h)),
                       c = fixedAt(coord(w), coord(h));
    CoverageSink sink(w, h);
    raster::rasterizeScanline(a, b, c, Interpolation::Perspective, w, h, sink);
    ASSERT_EQ(sink.count, edgeFunctionCoverage(a, b, c, w, h))
        << "triangle (" << a.X << "," << a.Y << ") (" << b.X << "," << b.Y << ") (" << c.X << "," << c.Y << ")";
    ++tested;
  }
  EXPECT_EQ(tested, 4000);
}

// A jittered grid of shared vertices covering more than the image: every pixel is drawn exactly once. Each
// vertex moves by less than a fifth of a cell in each axis, so every quad stays convex and both its
// triangles keep their winding (a larger jitter can fold a quad over its diagonal: an overlap that is
// the mesh's, not the rasterizer's).
TEST(Scanline, WatertightMesh) {
  const int w = 97, h = 61, n = 13;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  std::vector<ScreenVertex> grid;
  const double sx = (w + 8.0) / n, sy = (h + 8.0) / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool border = i == 0 || j == 0 || i == n || j == n;
      // Drawn one after the other: the order of a call's arguments is the compiler's (GCC and clang differ).
      const double jx = border ? 0 : jitter(rng), jy = border ? 0 : jitter(rng);
      grid.push_back(at(-4 + i * sx + jx * sx, -4 + j * sy + jy * sy));
    }
  CoverageSink sink(w, h);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const ScreenVertex& v00 = grid[j * (n + 1) + i];
      const ScreenVertex& v10 = grid[j * (n + 1) + i + 1];
      const ScreenVertex& v01 = grid[(j + 1) * (n + 1) + i];
      const ScreenVertex& v11 = grid[(j + 1) * (n + 1) + i + 1];
      raster::rasterizeScanline(v00, v10, v11, Interpolation::Perspective, w, h, sink);
      raster::rasterizeScanline(v00, v11, v01, Interpolation::Perspective, w, h, sink);
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_EQ(sink.count[y * w + x], 1) << "pixel " << x << "," << y;
}

// A fan around one vertex in the middle of the image, with vertices exactly on pixel centres: again once.
TEST(Scanline, WatertightFan) {
  const int w = 40, h = 40, spokes = 37;
  CoverageSink sink(w, h);
  const ScreenVertex centre = at(20.5, 20.5);
  std::vector<ScreenVertex> rim;
  for (int i = 0; i < spokes; ++i) {
    const double a = 2.0 * M_PI * i / spokes;
    rim.push_back(at(20.5 + std::round(40 * std::cos(a)), 20.5 + std::round(40 * std::sin(a))));
  }
  for (int i = 0; i < spokes; ++i)
    raster::rasterizeScanline(centre, rim[i], rim[(i + 1) % spokes], Interpolation::Perspective, w, h, sink);
  for (int i = 0; i < w * h; ++i) ASSERT_EQ(sink.count[i], 1) << "pixel " << i % w << "," << i / w;
}

// Nothing is drawn outside the image, however far the triangle reaches.
TEST(Scanline, HugeTriangleStaysInsideTheImage) {
  const int w = 16, h = 9;
  CoverageSink sink(w, h);
  raster::rasterizeScanline(at(-1e5, -1e5), at(3e5, -1e5), at(-1e5, 3e5), Interpolation::Perspective, w, h, sink);
  for (int c : sink.count) EXPECT_EQ(c, 1);
}

// Interpolation across a triangle whose vertices all have the same w: perspective and screen agree, and the
// value at each pixel centre is the affine function of the position the vertices define.
TEST(Scanline, InterpolationEqualWAgrees) {
  const int w = 32, h = 32;
  // attribute = (x, y, 0) at each vertex: the interpolated value must be the pixel centre itself.
  auto vert = [](double x, double y) { return at(x, y, glm::vec3(x, y, 0), 0.25f); };
  CoverageSink persp(w, h), screen(w, h);
  raster::rasterizeScanline(vert(1, 2), vert(30, 5), vert(9, 29), Interpolation::Perspective, w, h, persp);
  raster::rasterizeScanline(vert(1, 2), vert(30, 5), vert(9, 29), Interpolation::Screen, w, h, screen);
  int n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!persp.count[y * w + x]) continue;
      ++n;
      EXPECT_NEAR(persp.attrs[y * w + x].pWorld.x, x + 0.5f, 1e-3);
      EXPECT_NEAR(persp.attrs[y * w + x].pWorld.y, y + 0.5f, 1e-3);
      EXPECT_NEAR(screen.attrs[y * w + x].pWorld.x, persp.attrs[y * w + x].pWorld.x, 1e-3);
    }
  EXPECT_GT(n, 300);
}

// Different w: perspective-correct interpolation gives attribute = (Σ λi·ai/wi) / (Σ λi/wi), screen gives
// Σ λi·ai (λ the screen-space barycentrics). Both are checked against those formulas computed in double.
TEST(Scanline, PerspectiveVersusScreen) {
  const int w = 40, h = 40;
  const double P[3][2] = {{2, 3}, {37, 6}, {12, 36}};
  const double invW[3] = {1.0, 0.25, 0.5};
  const double A[3] = {0.0, 10.0, 4.0};
  std::vector<ScreenVertex> v;
  for (int i = 0; i < 3; ++i) v.push_back(at(P[i][0], P[i][1], glm::vec3(A[i], 0, 0), static_cast<float>(invW[i])));
  CoverageSink persp(w, h), screen(w, h);
  raster::rasterizeScanline(v[0], v[1], v[2], Interpolation::Perspective, w, h, persp);
  raster::rasterizeScanline(v[0], v[1], v[2], Interpolation::Screen, w, h, screen);
  const double area = (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[2][0] - P[0][0]) * (P[1][1] - P[0][1]);
  double maxDifference = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!persp.count[y * w + x]) continue;
      const double px = x + 0.5, py = y + 0.5;
      double l[3];
      for (int i = 0; i < 3; ++i) {
        const double* p = P[(i + 1) % 3];
        const double* q = P[(i + 2) % 3];
        l[i] = ((q[0] - p[0]) * (py - p[1]) - (q[1] - p[1]) * (px - p[0])) / area;
      }
      const double screenValue = l[0] * A[0] + l[1] * A[1] + l[2] * A[2];
      const double perspValue = (l[0] * A[0] * invW[0] + l[1] * A[1] * invW[1] + l[2] * A[2] * invW[2]) /
                                (l[0] * invW[0] + l[1] * invW[1] + l[2] * invW[2]);
      EXPECT_NEAR(screen.attrs[y * w + x].pWorld.x, screenValue, 2e-3) << x << "," << y;
      EXPECT_NEAR(persp.attrs[y * w + x].pWorld.x, perspValue, 2e-3) << x << "," << y;
      maxDifference = std::max(maxDifference, std::abs(perspValue - screenValue));
    }
  EXPECT_GT(maxDifference, 1.0);  // the two modes really differ here
}
