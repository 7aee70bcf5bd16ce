// Pictures: known configurations give pixels of the right colour at the right place (decoded
// with libpng), the topmost particle wins in the surface view, the section radius is exact, and
// the gnuplot curves are written (or a clear error names gnuplot when it is missing).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "dem/io/pictures.hpp"
#include "temp_dir.hpp"

namespace {

constexpr double R = 0.035;

TEST(Pictures, SurfaceViewShowsALargeParticleWhereItIsInRed) {
  io_test::TempDir dir;
  dem::Particles p;
  p.add({0.010, -0.008, -0.01}, 2e-3, 1308.0, 1);  // large, right of the axis centre, below y=0
  const std::string path = dir.file("surface.png");
  dem::surface_view_png(path, p, R);
  const dem::Image img = dem::read_png(path);
  const auto f = dem::picture_frame(R);
  ASSERT_EQ(img.width, f.size);
  ASSERT_EQ(img.height, f.size);
  EXPECT_EQ(img.at(f.col_of(0.010), f.row_of(-0.008)), dem::kLargeColour);
  EXPECT_EQ(img.at(f.col_of(0.010 + 1.5e-3), f.row_of(-0.008)), dem::kLargeColour) << "inner 87 %";
  EXPECT_EQ(img.at(f.col_of(0.010 + 2.3e-3), f.row_of(-0.008)), dem::kBackground) << "too big";
  EXPECT_EQ(img.at(f.col_of(-0.010), f.row_of(0.008)), dem::kBackground) << "mirrored axes";
  EXPECT_EQ(img.at(f.col_of(-R), f.row_of(0.0)), dem::kOutline) << "no tumbler outline";
  EXPECT_EQ(img.at(f.col_of(0.0), f.row_of(0.0)), dem::kBackground);
}

TEST(Pictures, SurfaceViewPaintsTheTopmostParticleLast) {
  io_test::TempDir dir;
  dem::Particles p;
  p.add({0.0, 0.0, -0.005}, 2e-3, 1308.0, 0);  // small, on top
  p.add({0.0, 0.0, -0.010}, 3e-3, 1308.0, 1);  // large, underneath, stored after it
  p.add_fixed({0.0, 0.0, 0.034}, 5e-3);         // wall particle above everything: omitted
  const std::string path = dir.file("surface.png");
  dem::surface_view_png(path, p, R);
  const dem::Image img = dem::read_png(path);
  const auto f = dem::picture_frame(R);
  EXPECT_EQ(img.at(f.col_of(0.0), f.row_of(0.0)), dem::kSmallColour);
  EXPECT_EQ(img.at(f.col_of(2.5e-3), f.row_of(0.0)), dem::kLargeColour) << "large rim hidden";

  dem::PictureOptions with_wall;
  with_wall.show_wall = true;
  dem::surface_view_png(path, p, R, with_wall);
  EXPECT_EQ(dem::read_png(path).at(f.col_of(0.0), f.row_of(0.0)), dem::kWallColour);
}

TEST(Pictures, CrossSectionDrawsTheExactSectionRadius) {
  io_test::TempDir dir;
  dem::Particles p;
  // Centre 1.2 mm off the plane y = 0: the section radius is √(2² − 1.2²) = 1.6 mm.
  p.add({-0.012, 0.0012, -0.02}, 2e-3, 1308.0, 0);
  p.add({0.015, 0.0025, -0.02}, 2e-3, 1308.0, 1);  // 2.5 mm off the plane: not cut, not drawn
  p.add_fixed({0.0, 0.0, -R}, 1e-3);                // wall particle, grey
  dem::PictureOptions opt;
  opt.size_px = 1000;
  const std::string path = dir.file("section.png");
  dem::cross_section_png(path, p, R, 0.0, opt);
  const dem::Image img = dem::read_png(path);
  const auto f = dem::picture_frame(R, opt);
  const double px = f.pixel();
  EXPECT_EQ(img.at(f.col_of(-0.012), f.row_of(-0.02)), dem::kSmallColour);
  EXPECT_EQ(img.at(f.col_of(-0.012 + 1.6e-3 - 1.5 * px), f.row_of(-0.02)), dem::kSmallColour);
  EXPECT_EQ(img.at(f.col_of(-0.012 + 1.6e-3 + 1.5 * px), f.row_of(-0.02)), dem::kBackground)
      << "drew the full radius instead of the section";
  EXPECT_EQ(img.at(f.col_of(-0.012), f.row_of(-0.02 + 1.6e-3 - 1.5 * px)), dem::kSmallColour)
      << "z is not vertical";
  EXPECT_EQ(img.at(f.col_of(0.015), f.row_of(-0.02)), dem::kBackground);
  EXPECT_EQ(img.at(f.col_of(0.0), f.row_of(-R + 0.5e-3)), dem::kWallColour);
  EXPECT_EQ(img.at(f.col_of(R), f.row_of(0.0)), dem::kOutline);
}

TEST(Pictures, NoHalfWrittenFileOnFailure) {
  io_test::TempDir dir;
  dem::Particles p;
  EXPECT_THROW(dem::cross_section_png(dir.file("s.png"), p, R, 2 * R), std::invalid_argument);
  EXPECT_THROW(dem::write_png(dir.file("missing-dir/x.png"), dem::Image{1, 1, {0, 0, 0}}),
               std::runtime_error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Pictures, GnuplotDrawsSeriesAndProfiles) {
  io_test::TempDir dir;
  std::vector<double> t, i1, i2;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(0.1 * k);
    i1.push_back(-0.1 * (1.0 - std::exp(-0.05 * k)));
    i2.push_back(0.05 * std::sin(0.1 * k));
  }
  const std::string series = dir.file("I.png");
  dem::plot_series_png(series, "axial segregation index", "t [s]", "I", t, {{"I(t)", i1}, {"seed 2", i2}});
  const dem::Image img = dem::read_png(series);
  EXPECT_EQ(img.width, 900);
  EXPECT_EQ(img.height, 600);
  int coloured = 0;
  for (std::size_t k = 0; k + 2 < img.rgb.size(); k += 3)
    coloured += !(img.rgb[k] == img.rgb[k + 1] && img.rgb[k + 1] == img.rgb[k + 2]);
  EXPECT_GT(coloured, 500) << "no curves drawn";

  const std::string profiles = dir.file("profiles.png");
  dem::plot_profiles_png(profiles, {-0.02, 0.0, 0.02}, {0.8, 0.5, 0.2}, {0.2, 0.5, 0.8});
  EXPECT_EQ(dem::read_png(profiles).width, 900);
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"I.png", "profiles.png"})) << "temporaries left";
  EXPECT_THROW(dem::plot_series_png(series, "x", "t", "I", t, {{"short", {1.0}}}),
               std::invalid_argument);
}

TEST(Pictures, MissingGnuplotIsAClearError) {
  io_test::TempDir dir;
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", dir.file("empty").c_str(), 1);
  try {
    dem::plot_series_png(dir.file("I.png"), "x", "t", "I", {0.0, 1.0}, {{"I", {0.0, 1.0}}});
    ADD_FAILURE() << "drew without gnuplot";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  setenv("PATH", old_path.c_str(), 1);
  EXPECT_TRUE(dir.entries().empty()) << "left a file behind";
}

}  // namespace
