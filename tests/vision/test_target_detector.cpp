// The target detector on synthetic frames (tests/vision/synthetic_disc.hpp: exactly anti-aliased
// discs of known sub-pixel centre, no rendering): the centroid against the exact centre, the
// border and empty frames, the largest of two blobs, the lens (assumed = true and assumed = 0),
// the constructor's checks, and the labelling against cv::connectedComponentsWithStats.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/run_labelling.hpp"
#include "vision/synthetic_disc.hpp"
#include "visforce/vision/lens.hpp"
#include "visforce/vision/target_detector.hpp"

namespace visforce {
namespace {

using synthetic::Disc;
using synthetic::Frame;
using synthetic::Scene;

// The centroid's tolerance [px]. Over 100 seeded discs of radius 10–30 px (the test below) the
// coverage-weighted centroid was measured at worst 0.020 px and 0.006 px on average from the
// exact centre; what remains is the frame's 8-bit rounding of the edge pixels (a coverage step of
// ~1/140 in the red channel) and the 16 × 16 supersampling (its subpixels' centroid is within
// 0.002 px of the centre). 0.05 px is 2.5 times the worst seen and half the 0.1 px aimed at.
constexpr double kCentroidTolerance = 0.05;
constexpr double kMeanTolerance = 0.015;  // 2.5 times the measured mean

CameraParameters camera(int width = 640, int height = 480) {
  CameraParameters p;
  p.image_size = std::array<double, 2>{static_cast<double>(width), static_cast<double>(height)};
  return p;
}

/// f of the ideal pixel uv by the pixel convention: (u − c_u, c_v − v).
Vec2 f_of(const Vec2& uv, int width = 640, int height = 480) {
  return {uv[0] - 0.5 * (width - 1), 0.5 * (height - 1) - uv[1]};
}

Disc random_disc(std::mt19937& rng, int width, int height, double margin) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Disc d;
  d.radius = 10 + 20 * unit(rng);
  const double keep = d.radius + margin;
  d.u = keep + unit(rng) * (width - 1 - 2 * keep);
  d.v = keep + unit(rng) * (height - 1 - 2 * keep);
  return d;
}

TEST(TargetDetector, CentroidMatchesExactCentre) {
  const Scene scene;
  TargetDetector detector(camera(), TargetAppearance{}, LensDistortion{});
  std::mt19937 rng(1306);
  double worst = 0, sum = 0;
  constexpr int n = 100;
  for (int i = 0; i < n; ++i) {
    const Disc d = random_disc(rng, scene.width, scene.height, 3.0);
    Frame frame(scene);
    frame.add(d);
    const FrameCapture c = detector.detect(frame.image());
    ASSERT_TRUE(c.found) << "disc " << i;
    EXPECT_FALSE(c.touches_border);
    const double error = (c.f - f_of({d.u, d.v})).norm();
    EXPECT_LT(error, kCentroidTolerance) << "disc " << i << " at (" << d.u << ", " << d.v << ") r " << d.radius;
    // The pixel before undistortion is the centroid itself (a pinhole lens).
    EXPECT_NEAR((c.pixel - Vec2(d.u, d.v)).norm(), error, 1e-9);
    // The mask keeps the pixels more than about half covered: its area is πr² to within half a
    // pixel along the whole outline.
    EXPECT_NEAR(c.area, std::numbers::pi * d.radius * d.radius, std::numbers::pi * d.radius);
    worst = std::max(worst, error);
    sum += error;
  }
  std::printf("centroid error over %d discs: worst %.4f px, mean %.4f px\n", n, worst, sum / n);
  RecordProperty("worst_px", std::to_string(worst));
  RecordProperty("mean_px", std::to_string(sum / n));
  EXPECT_LT(sum / n, kMeanTolerance);
}

TEST(TargetDetector, StrongerLightingGradientAndSmallerFrame) {
  // A 320 × 240 frame whose light falls by half across it: the weight is a chromaticity, so the
  // lighting moves nothing.
  Scene scene;
  scene.width = 320;
  scene.height = 240;
  scene.gradient = 0.5;
  TargetDetector detector(camera(320, 240), TargetAppearance{}, LensDistortion{});
  std::mt19937 rng(240);
  for (int i = 0; i < 10; ++i) {
    const Disc d = random_disc(rng, scene.width, scene.height, 3.0);
    Frame frame(scene);
    frame.add(d);
    const FrameCapture c = detector.detect(frame.image());
    ASSERT_TRUE(c.found);
    EXPECT_LT((c.f - f_of({d.u, d.v}, 320, 240)).norm(), kCentroidTolerance) << "disc " << i;
  }
}

TEST(TargetDetector, DiscAtTheBorderIsNotFound) {
  const Scene scene;
  TargetDetector detector(camera(), TargetAppearance{}, LensDistortion{});
  const double r = 20;
  // Past each of the four edges.
  for (const Vec2& centre : {Vec2(r - 6, 240), Vec2(639 - r + 6, 200), Vec2(300, r - 6), Vec2(330, 479 - r + 6)}) {
    Frame frame(scene);
    frame.add({centre[0], centre[1], r});
    const FrameCapture c = detector.detect(frame.image());
    EXPECT_FALSE(c.found) << centre.transpose();
    EXPECT_TRUE(c.touches_border) << centre.transpose();
    EXPECT_GT(c.area, 0);
  }
  // Within a pixel of the edge: the outermost column's centre is at u = 0 and the pixel spans
  // [−0.5, 0.5]; a disc whose leftmost point is at u = 1 covers none of it, one at u = −0.2
  // covers more than half of the column's pixel on its horizontal diameter.
  {
    Frame frame(scene);
    frame.add({r + 1.0, 240.3, r});
    const FrameCapture c = detector.detect(frame.image());
    EXPECT_TRUE(c.found);
    EXPECT_FALSE(c.touches_border);
  }
  {
    Frame frame(scene);
    frame.add({r - 0.2, 240.3, r});
    const FrameCapture c = detector.detect(frame.image());
    EXPECT_FALSE(c.found);
    EXPECT_TRUE(c.touches_border);
  }
}

TEST(TargetDetector, EmptyFrameIsNotFound) {
  const Scene scene;
  TargetDetector detector(camera(), TargetAppearance{}, LensDistortion{});
  const FrameCapture c = detector.detect(Frame(scene).image());
  EXPECT_FALSE(c.found);
  EXPECT_FALSE(c.touches_border);
  EXPECT_EQ(c.area, 0);
  // A frame of another size is no frame of this camera, and not an exception.
  const FrameCapture other = detector.detect(RgbImage(320, 240));
  EXPECT_FALSE(other.found);
  // A speck of the target's colour below the minimum area is not the target.
  RgbImage speck = Frame(scene).image();
  for (int u = 100; u < 102; ++u) {
    for (int v = 100; v < 102; ++v) {
      std::uint8_t* p = speck.pixel(u, v);
      p[0] = 230;
      p[1] = 46;
      p[2] = 23;
    }
  }
  EXPECT_FALSE(detector.detect(speck).found);
}

TEST(TargetDetector, TwoDiscsGiveTheLargerOne) {
  const Scene scene;
  TargetDetector detector(camera(), TargetAppearance{}, LensDistortion{});
  // The smaller disc first in scan order (above), then the larger; and the other way round.
  for (const bool larger_first : {false, true}) {
    const Disc small{400.3, larger_first ? 400.6 : 80.2, 15};
    const Disc large{200.7, larger_first ? 90.4 : 300.1, 25};
    Frame frame(scene);
    frame.add(small);
    frame.add(large);
    const FrameCapture c = detector.detect(frame.image());
    ASSERT_TRUE(c.found);
    EXPECT_LT((c.f - f_of({large.u, large.v})).norm(), kCentroidTolerance);
    EXPECT_NEAR(c.area, std::numbers::pi * 25 * 25, std::numbers::pi * 25);
  }
  // Close enough that the smaller one's edge enters the larger one's window (2 px apart): its
  // pixels there weigh nothing, and the anti-aliased fringe it leaves moves the centroid little.
  Frame frame(scene);
  const Disc large{300.2, 240.7, 25}, small{300.2 + 25 + 2 + 10, 240.7, 10};
  frame.add(large);
  frame.add(small);
  const FrameCapture c = detector.detect(frame.image());
  ASSERT_TRUE(c.found);
  EXPECT_LT((c.f - f_of({large.u, large.v})).norm(), kCentroidTolerance);
}

// A lens a user might calibrate: barrel distortion of ~18 px at the frame's corners.
constexpr LensDistortion kLens{-0.25, 0.08, 0.002, -0.001, 0.0};

TEST(TargetDetector, DistortedDiscWithTheTrueLensGivesTheUndistortedCentre) {
  Scene scene;
  scene.lens = kLens;
  TargetDetector detector(camera(), TargetAppearance{}, kLens);
  TargetDetector pinhole(camera(), TargetAppearance{}, LensDistortion{});
  std::mt19937 rng(2506);
  const Vec2 c(319.5, 239.5);
  double worst_offset = 0, worst = 0, worst_pinhole = 0;
  for (int i = 0; i < 12; ++i) {
    // Anywhere the distorted disc stays 3 px inside the frame (the corners distort most).
    const Disc d = random_disc(rng, scene.width, scene.height, 22.0);
    Frame frame(scene);
    const synthetic::Coverage coverage = frame.add(d);
    const RgbImage image = frame.image();
    const FrameCapture found = detector.detect(image);
    ASSERT_TRUE(found.found) << "disc " << i;

    // The disc's image through the lens is not a disc, and the centroid of that region is not
    // the image of the disc's centre: to second order it is off by ~(r²/4) times the lens's
    // second derivatives, ~0.05 px here. The offset is computed exactly from the drawn coverage
    // (its undistorted centroid against the centre) and added to the tolerance.
    const Vec2 region = coverage.centroid;
    const Vec2 region_undistorted = c + 1000.0 * synthetic::undistort_newton((region - c) / 1000.0, kLens);
    const double offset = (region_undistorted - Vec2(d.u, d.v)).norm();
    worst_offset = std::max(worst_offset, offset);
    EXPECT_LT(offset, 0.2) << "the second-order estimate is ~0.05 px";

    // The centroid itself, before undistortion, is the region's to the centroid's tolerance.
    EXPECT_LT((found.pixel - region).norm(), kCentroidTolerance) << "disc " << i;
    const double error = (found.f - f_of({d.u, d.v})).norm();
    worst = std::max(worst, error);
    // The lens magnifies by at most ~1.3 here, so the centroid's error maps to ≤ 1.3 times it.
    EXPECT_LT(error, 1.3 * kCentroidTolerance + offset) << "disc " << i;

    // Assumed pinhole: the error is the distortion at that point, distort_pixel(centre) − centre
    // in the pixel convention (f_y along −v), to the centroid's tolerance and the offset of the
    // region's centroid from the distorted centre.
    const FrameCapture naive = pinhole.detect(image);
    ASSERT_TRUE(naive.found);
    const Vec2 shift = distort_pixel({d.u, d.v}, c, 1000.0, kLens) - Vec2(d.u, d.v);
    const Vec2 predicted(shift[0], -shift[1]);
    const double region_offset = (region - distort_pixel({d.u, d.v}, c, 1000.0, kLens)).norm();
    const Vec2 naive_error = naive.f - f_of({d.u, d.v});
    EXPECT_LT((naive_error - predicted).norm(), kCentroidTolerance + region_offset)
        << "disc " << i << ": error " << naive_error.transpose() << ", predicted " << predicted.transpose();
    worst_pinhole = std::max(worst_pinhole, (naive_error - predicted).norm());
  }
  std::printf("distorted discs: worst error %.4f px with the true lens, region offset up to %.4f px; "
              "assumed pinhole: worst departure from the predicted distortion %.4f px\n",
              worst, worst_offset, worst_pinhole);
}

TEST(TargetDetector, ConstructorChecksItsInputs) {
  const auto expect_invalid = [](const CameraParameters& p, const TargetAppearance& a, const std::string& key) {
    try {
      TargetDetector detector(p, a, LensDistortion{});
      ADD_FAILURE() << "no exception for " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_invalid(CameraParameters{}, TargetAppearance{}, "camera.image_size");
  CameraParameters fractional = camera();
  (*fractional.image_size)[0] = 640.5;
  expect_invalid(fractional, TargetAppearance{}, "camera.image_size[0]");
  CameraParameters zero_focal = camera();
  zero_focal.focal_length = 0;
  expect_invalid(zero_focal, TargetAppearance{}, "camera.focal_length");
  TargetAppearance bright;
  bright.colour = {1.2, 0.2, 0.1};
  expect_invalid(camera(), bright, "target.appearance.colour[0]");
  TargetAppearance grey;
  grey.colour = {0.5, 0.5, 0.52};
  expect_invalid(camera(), grey, "target.appearance.colour");
  TargetAppearance black;
  black.colour = {0, 0, 0};
  expect_invalid(camera(), black, "target.appearance.colour");
}

TEST(TargetDetector, OtherTargetColours) {
  // A green and a blue target over the same background.
  for (const std::array<double, 3> colour : {std::array<double, 3>{0.1, 0.9, 0.2}, std::array<double, 3>{0.1, 0.3, 1.0}}) {
    Scene scene;
    scene.colour = colour;
    TargetAppearance appearance;
    appearance.colour = colour;
    TargetDetector detector(camera(), appearance, LensDistortion{});
    Frame frame(scene);
    const Disc d{250.37, 190.81, 20};
    frame.add(d);
    const FrameCapture c = detector.detect(frame.image());
    ASSERT_TRUE(c.found);
    EXPECT_LT((c.f - f_of({d.u, d.v})).norm(), kCentroidTolerance);
  }
}

TEST(RunLabelling, LargestComponentMatchesOpenCv) {
  // Random masks dense enough for many components joined only diagonally, against OpenCV's
  // 8-connected labelling.
  std::mt19937 rng(77);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 40 + trial * 3, h = 30 + trial;
    const double density = 0.3 + 0.01 * trial;
    cv::Mat mask(h, w, CV_8UC1);
    std::bernoulli_distribution set(density);
    for (int r = 0; r < h; ++r) {
      for (int col = 0; col < w; ++col) mask.at<std::uint8_t>(r, col) = set(rng) ? 255 : 0;
    }
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    int best = 0, best_area = 0, ties = 0;
    for (int i = 1; i < n; ++i) {
      const int area = stats.at<int>(i, cv::CC_STAT_AREA);
      if (area > best_area) {
        best = i;
        best_area = area;
        ties = 0;
      } else if (area == best_area) {
        ++ties;
      }
    }
    vision_detail::RunLabelling labelling(w, h);
    const vision_detail::Blob blob = labelling.largest(mask.ptr<std::uint8_t>(0), mask.step[0]);
    ASSERT_EQ(blob.area, best_area) << "trial " << trial;
    if (ties == 0 && best > 0) {
      EXPECT_EQ(blob.left, stats.at<int>(best, cv::CC_STAT_LEFT));
      EXPECT_EQ(blob.top, stats.at<int>(best, cv::CC_STAT_TOP));
      EXPECT_EQ(blob.right, stats.at<int>(best, cv::CC_STAT_LEFT) + stats.at<int>(best, cv::CC_STAT_WIDTH) - 1);
      EXPECT_EQ(blob.bottom, stats.at<int>(best, cv::CC_STAT_TOP) + stats.at<int>(best, cv::CC_STAT_HEIGHT) - 1);
    }
  }
  // No set pixel: no component.
  cv::Mat empty = cv::Mat::zeros(7, 9, CV_8UC1);
  vision_detail::RunLabelling labelling(9, 7);
  EXPECT_EQ(labelling.largest(empty.ptr<std::uint8_t>(0), empty.step[0]).area, 0);
}

}  // namespace
}  // namespace visforce
