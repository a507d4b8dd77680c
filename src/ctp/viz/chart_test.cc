#include "ctp/viz/chart.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "ctp/common/error.h"

namespace ctp::viz {
namespace {

TEST(NiceTicks, CoverTheRangeWithRoundSteps) {
  const auto t = nice_ticks(0.0, 9.7, 6);
  ASSERT_GE(t.size(), 4U);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_LE(t.back(), 9.7);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 2.0);
  const auto n = nice_ticks(-4.0, 4.0, 8);
  EXPECT_DOUBLE_EQ(n.front(), -4.0);
  EXPECT_DOUBLE_EQ(n.back(), 4.0);
}

TEST(Chart, WritesAFigure) {
  FigureSpec f;
  f.title = "test";
  f.x_label = "time (s)";
  Panel p;
  p.y_label = "speed (m/s)";
  p.series.push_back({"ego", {0, 1, 2, 3}, {0, 2, 3, 3.5}, {palette(0), 2.0, {}}});
  f.panels.push_back(p);
  const auto dir = std::filesystem::temp_directory_path() / "ctp_chart_test";
  std::filesystem::create_directories(dir);
  write_chart(f, (dir / "c.png").string(), (dir / "c.svg").string());
  EXPECT_GT(std::filesystem::file_size(dir / "c.png"), 1000U);
  EXPECT_GT(std::filesystem::file_size(dir / "c.svg"), 1000U);
  EXPECT_THROW(write_chart(f, "/nonexistent/c.png"), Error);
}

// The PNG's height (big-endian, bytes 20-23 of the IHDR chunk).
std::uint32_t png_height(const std::filesystem::path& png) {
  std::ifstream in(png, std::ios::binary);
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), 24);
  return (std::uint32_t{b[20]} << 24U) | (std::uint32_t{b[21]} << 16U) | (std::uint32_t{b[22]} << 8U) | b[23];
}

// Six panels in three columns take two rows: the height of two stacked panels, not six.
TEST(Chart, PanelsSideBySideTakeRowsOfColumns) {
  FigureSpec f;
  f.panel_height_px = 200;
  Panel p;
  p.series.push_back({"ego", {0, 1, 2}, {0, 2, 3}, {palette(0), 2.0, {}}});
  f.panels.assign(6, p);
  const auto dir = std::filesystem::temp_directory_path() / "ctp_chart_grid_test";
  std::filesystem::create_directories(dir);
  write_chart(f, (dir / "grid.png").string(), "", 3);
  write_chart(f, (dir / "stacked.png").string());
  EXPECT_EQ(png_height(dir / "grid.png"), 36U + 2U * 200U + 44U);
  EXPECT_EQ(png_height(dir / "stacked.png"), 36U + 6U * 200U + 44U);
}

}  // namespace
}  // namespace ctp::viz
