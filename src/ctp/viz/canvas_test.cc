#include "ctp/viz/canvas.h"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ctp/common/error.h"

namespace ctp::viz {
namespace {

TEST(Canvas, WorldToPixelKeepsAspectAndFlipsY) {
  Bounds b;
  b.include({0.0, 0.0});
  b.include({10.0, 5.0});
  const Canvas c(b, 220, 10.0);
  EXPECT_DOUBLE_EQ(c.px_per_m(), 20.0);
  EXPECT_EQ(c.height_px(), 120);
  const geometry::Vec2 origin = c.to_px({0.0, 0.0});
  EXPECT_DOUBLE_EQ(origin.x, 10.0);
  EXPECT_DOUBLE_EQ(origin.y, 110.0);
  const geometry::Vec2 top_right = c.to_px({10.0, 5.0});
  EXPECT_DOUBLE_EQ(top_right.x, 210.0);
  EXPECT_DOUBLE_EQ(top_right.y, 10.0);
}

TEST(Canvas, WritesPngAndSvgOfTheSameSize) {
  Bounds b;
  b.include({-5.0, -5.0});
  b.include({5.0, 5.0});
  Canvas c(b, 200);
  c.fill_background(Color::hex(0xffffff));
  const std::array<geometry::Vec2, 3> tri{geometry::Vec2{-4, -4}, geometry::Vec2{4, -4}, geometry::Vec2{0, 4}};
  c.polygon(tri, Color::hex(0xff8800, 0.5), Stroke{Color::hex(0x000000), 2.0, {}});
  c.text({0.0, 0.0}, "CTP", 12.0, Color::hex(0xd62728), Anchor::centre);
  const auto dir = std::filesystem::temp_directory_path() / "ctp_canvas_test";
  std::filesystem::create_directories(dir);
  c.write_png((dir / "t.png").string());
  c.write_svg((dir / "t.svg").string());
  std::ifstream png((dir / "t.png").string(), std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::ifstream svg((dir / "t.svg").string());
  std::stringstream ss;
  ss << svg.rdbuf();
  EXPECT_NE(ss.str().find("<svg"), std::string::npos);
  EXPECT_NE(ss.str().find("width=\"200\""), std::string::npos) << ss.str().substr(0, 300);
  EXPECT_THROW(c.write_png("/nonexistent-dir/x.png"), Error);
}

TEST(Colormap, EndsAndClamp) {
  const Color lo = colormap(0.0);
  const Color hi = colormap(1.0);
  EXPECT_NEAR(lo.r, 0x44 / 255.0, 1e-12);
  EXPECT_NEAR(hi.b, 0x25 / 255.0, 1e-12);
  EXPECT_DOUBLE_EQ(colormap(-3.0).r, lo.r);
  EXPECT_DOUBLE_EQ(colormap(7.0).g, hi.g);
}

}  // namespace
}  // namespace ctp::viz
