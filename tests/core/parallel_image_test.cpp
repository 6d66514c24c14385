#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <vector>

#include "tessera/core/image.h"
#include "tessera/core/parallel.h"
#include "tessera/core/progress.h"

namespace tessera {
namespace {

TEST(ParallelFor, CoversEveryIndexOnceInFixedChunks) {
  for (size_t count : {0u, 1u, 7u, 1000u, 100003u}) {
    std::vector<std::atomic<int>> hits(count);
    std::vector<std::pair<size_t, size_t>> chunks(chunkCount(count, 64));
    parallelFor(count, 64, [&](size_t b, size_t e) {
      chunks[b / 64] = {b, e};
      for (size_t i = b; i < e; ++i) hits[i]++;
    });
    for (size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i], 1) << i;
    for (size_t c = 0; c < chunks.size(); ++c) {
      EXPECT_EQ(chunks[c].first, c * 64);
      EXPECT_EQ(chunks[c].second, std::min(count, c * 64 + 64));
    }
  }
}

// A float sum reduced per fixed chunk then in chunk order is the same for any thread count.
TEST(ParallelFor, ChunkedReductionIsThreadCountIndependent) {
  std::vector<float> values(1 << 16);
  for (size_t i = 0; i < values.size(); ++i) values[i] = 1.0f / float(i + 1);
  auto sum = [&](int threads) {
    ThreadLimit limit(threads);
    std::vector<float> partial(chunkCount(values.size(), 1000));
    parallelFor(values.size(), 1000, [&](size_t b, size_t e) {
      float s = 0;
      for (size_t i = b; i < e; ++i) s += values[i];
      partial[b / 1000] = s;
    });
    return std::accumulate(partial.begin(), partial.end(), 0.0f);
  };
  float one = sum(1);
  EXPECT_EQ(one, sum(2));
  EXPECT_EQ(one, sum(0));
}

TEST(Image, PngRoundTripIsExact) {
  Image img(37, 11, 4);
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = uint8_t(i * 31 + 7);
  auto path =
      std::filesystem::temp_directory_path() / ("tessera_png_" + std::to_string(getpid()) + ".png");
  ASSERT_TRUE(writePng(path.string(), img));
  auto back = readImage(path.string());
  std::filesystem::remove(path);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(*back, img);
}

TEST(Image, UnreadableFileIsNamedInError) {
  std::vector<uint8_t> junk = {1, 2, 3, 4, 5};
  auto r = decodeImage(junk.data(), junk.size(), "junk.png");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("junk.png"), std::string::npos);
  auto missing = readImage("/nonexistent/dir/x.png");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("/nonexistent/dir/x.png"), std::string::npos);
}

TEST(Image, OversizedHeaderIsRefusedBeforeDecoding) {
  Image img(64, 64, 3);
  std::vector<uint8_t> png = encodePng(img);
  auto r = decodeImage(png.data(), png.size(), "big.png", 0, 1000);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("over the limit"), std::string::npos);
}

TEST(Progress, SilentWhenDisabledButCounts) {
  Progress p("work", 10, /*enabled=*/false);
  testing::internal::CaptureStderr();
  for (int i = 0; i < 10; ++i) p.advance();
  p.finish();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(p.done(), 10u);
}

TEST(Progress, DrawsFinalLineWhenEnabled) {
  testing::internal::CaptureStderr();
  {
    Progress p("load", 4, /*enabled=*/true);
    p.advance(4);
  }
  std::string out = testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("load: 100% (4/4)"), std::string::npos) << out;
}

}  // namespace
}  // namespace tessera
