#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "frontend/encoded_image_size.h"
#include "frontend/image_loader.h"
#include "support/frontend_config.h"
#include "support/synthetic_image.h"
#include "support/temp_dir.h"

using namespace skidvio;
using skidvio::test::TempDir;

namespace {

/// Horizontal ramp, grey levels lo..hi.
cv::Mat ramp(int width, int height, int lo, int hi) {
  cv::Mat image(height, width, CV_8UC1);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      image.at<unsigned char>(v, u) = static_cast<unsigned char>(lo + (hi - lo) * u / (width - 1));
  return image;
}

std::string write(const TempDir& dir, const std::string& name, const cv::Mat& image) {
  const std::string path = (dir.path() / name).string();
  REQUIRE(cv::imwrite(path, image));
  return path;
}

/// The InputError message thrown by f, or "" when none.
template <class F>
std::string inputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("loadGreyImage: grey and colour PNG and JPEG give 8-bit grey", "[frontend]") {
  TempDir dir;
  const cv::Mat grey = ramp(64, 32, 10, 240);

  const cv::Mat png = loadGreyImage(write(dir, "grey.png", grey));
  CHECK(png.type() == CV_8UC1);
  CHECK(cv::norm(png, grey, cv::NORM_INF) == 0.0);  // lossless

  // Colour: pure blue, green and red thirds map to OpenCV's grey weights.
  cv::Mat colour(30, 30, CV_8UC3, cv::Scalar(0, 0, 0));
  colour(cv::Rect(0, 0, 10, 30)).setTo(cv::Scalar(255, 0, 0));
  colour(cv::Rect(10, 0, 10, 30)).setTo(cv::Scalar(0, 255, 0));
  colour(cv::Rect(20, 0, 10, 30)).setTo(cv::Scalar(0, 0, 255));
  const cv::Mat from_colour = loadGreyImage(write(dir, "colour.png", colour));
  REQUIRE(from_colour.type() == CV_8UC1);
  CHECK(std::abs(from_colour.at<unsigned char>(15, 5) - 29) <= 1);   // 0.114 * 255
  CHECK(std::abs(from_colour.at<unsigned char>(15, 15) - 150) <= 1); // 0.587 * 255
  CHECK(std::abs(from_colour.at<unsigned char>(15, 25) - 76) <= 1);  // 0.299 * 255

  const cv::Mat jpeg = loadGreyImage(write(dir, "grey.jpg", grey));
  CHECK(jpeg.type() == CV_8UC1);
  CHECK(jpeg.size() == grey.size());
  CHECK(cv::norm(jpeg, grey, cv::NORM_INF) <= 8.0);  // lossy, but close

  // 16-bit PNG: the high byte.
  cv::Mat deep;
  grey.convertTo(deep, CV_16U, 256.0);
  const cv::Mat from_deep = loadGreyImage(write(dir, "deep.png", deep));
  CHECK(from_deep.type() == CV_8UC1);
  CHECK(cv::norm(from_deep, grey, cv::NORM_INF) <= 1.0);
}

TEST_CASE("greyImage: one conversion for decoded files and images in memory", "[frontend]") {
  const cv::Mat grey = ramp(64, 32, 10, 240);
  CHECK(cv::norm(greyImage(grey), grey, cv::NORM_INF) == 0.0);

  // 16 bits: the high byte, truncated.
  cv::Mat deep(1, 3, CV_16UC1);
  deep.at<std::uint16_t>(0, 0) = 0xffff;
  deep.at<std::uint16_t>(0, 1) = 0x01ff;
  deep.at<std::uint16_t>(0, 2) = 0x0080;
  const cv::Mat from_deep = greyImage(deep);
  REQUIRE(from_deep.type() == CV_8UC1);
  CHECK(from_deep.at<unsigned char>(0, 0) == 255);
  CHECK(from_deep.at<unsigned char>(0, 1) == 1);
  CHECK(from_deep.at<unsigned char>(0, 2) == 0);

  // BGR and BGRA: OpenCV's weights; the alpha channel does not count.
  const cv::Mat bgr(2, 2, CV_8UC3, cv::Scalar(0, 0, 255));
  CHECK(std::abs(greyImage(bgr).at<unsigned char>(1, 1) - 76) <= 1);  // 0.299 * 255
  const cv::Mat bgra(2, 2, CV_8UC4, cv::Scalar(0, 255, 0, 7));
  CHECK(std::abs(greyImage(bgra).at<unsigned char>(1, 1) - 150) <= 1);  // 0.587 * 255

  // A colour image through a PNG file gives the very bytes of the image in
  // memory: what makes the ROS node and `run` on an imported bag agree.
  TempDir dir;
  cv::Mat colour(24, 40, CV_8UC3);
  cv::randu(colour, cv::Scalar::all(0), cv::Scalar::all(255));
  CHECK(cv::norm(loadGreyImage(write(dir, "colour.png", colour)), greyImage(colour), cv::NORM_INF) == 0.0);
  cv::Mat colour16;
  colour.convertTo(colour16, CV_16UC3, 257.0);
  CHECK(cv::norm(loadGreyImage(write(dir, "colour16.png", colour16)), greyImage(colour16), cv::NORM_INF) == 0.0);

  CHECK_THROWS_AS(greyImage(cv::Mat(2, 2, CV_32FC1, cv::Scalar(0.5))), std::invalid_argument);
  CHECK_THROWS_AS(greyImage(cv::Mat(2, 2, CV_8UC2, cv::Scalar(1, 2))), std::invalid_argument);
}

TEST_CASE("loadGreyImage: errors name the file", "[frontend]") {
  TempDir dir;
  const std::string missing = (dir.path() / "cam0" / "data" / "1403636579763555584.png").string();
  std::string message = inputErrorOf([&] { loadGreyImage(missing); });
  CHECK(message.find(missing) != std::string::npos);
  CHECK(message.find("does not exist") != std::string::npos);

  const std::string garbage = dir.write("broken.png", "this is not a png file").string();
  message = inputErrorOf([&] { loadGreyImage(garbage); });
  CHECK(message.find(garbage) != std::string::npos);
  CHECK(message.find("cannot decode") != std::string::npos);

  const std::string empty = dir.write("empty.png", "").string();
  CHECK(inputErrorOf([&] { loadGreyImage(empty); }).find(empty) != std::string::npos);
  CHECK(inputErrorOf([&] { loadGreyImage(dir.path().string()); }).find("directory") != std::string::npos);

  CHECK(decodeGreyImage({}).empty());
  CHECK(decodeGreyImage({1, 2, 3, 4}).empty());

  // A PNG cut anywhere before its end is "truncated", found before libpng reads it.
  const std::string whole = write(dir, "whole.png", ramp(64, 48, 10, 200));
  const std::string bytes = dir.read("whole.png");
  CHECK(loadGreyImage(whole).cols == 64);
  for (const std::size_t keep : {std::size_t(9), bytes.size() / 2, bytes.size() - 1}) {
    INFO("first " << keep << " of " << bytes.size() << " bytes");
    const std::string cut = dir.write("cut.png", bytes.substr(0, keep)).string();
    message = inputErrorOf([&] { loadGreyImage(cut); });
    CHECK(message.find(cut) != std::string::npos);
    CHECK(message.find("truncated PNG") != std::string::npos);
  }
}

TEST_CASE("encodedImageSize: PNG and JPEG headers, and a huge stated size refused before decoding", "[frontend]") {
  const cv::Mat image(3, 5, CV_8UC3, cv::Scalar(10, 20, 30));
  for (const char* format : {".png", ".jpg"}) {
    std::vector<unsigned char> encoded;
    REQUIRE(cv::imencode(format, image, encoded));
    const auto size = encodedImageSize(encoded);
    INFO(format);
    REQUIRE(size);
    CHECK(*size == cv::Size(5, 3));
  }
  CHECK_FALSE(encodedImageSize({'B', 'M', 0, 0}));

  // A 33-byte PNG stating 30000 x 30000 px RGB: OpenCV would allocate 2.7 GB first.
  const std::vector<unsigned char> huge = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                           0, 0, 0x75, 0x30, 0, 0, 0x75, 0x30, 8, 2, 0, 0, 0, 0, 0, 0, 0};
  REQUIRE(encodedImageSize(huge) == cv::Size(30000, 30000));
  CHECK(decodeGreyImage(huge).empty());
  TempDir dir;
  const std::string file = dir.write("huge.png", std::string(huge.begin(), huge.end())).string();
  const std::string message = inputErrorOf([&] { loadGreyImage(file); });
  CHECK(message.find(file) != std::string::npos);
  CHECK(message.find("30000 x 30000 px") != std::string::npos);
}

TEST_CASE("loadMask: binary, size-checked, not empty", "[frontend]") {
  TempDir dir;
  cv::Mat mask(40, 60, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 0, 60, 20)).setTo(7);  // any non-zero value is usable
  const std::string path = write(dir, "mask.png", mask);
  const cv::Mat loaded = loadMask(path, 60, 40);
  CHECK(loaded.type() == CV_8UC1);
  CHECK(loaded.at<unsigned char>(5, 5) == 255);
  CHECK(loaded.at<unsigned char>(30, 5) == 0);
  CHECK(cv::countNonZero(loaded) == 60 * 20);

  std::string message = inputErrorOf([&] { loadMask(path, 640, 400); });
  CHECK(message.find(path) != std::string::npos);
  CHECK(message.find("60 x 40") != std::string::npos);
  CHECK(message.find("640 x 400") != std::string::npos);

  const std::string black = write(dir, "black.png", cv::Mat(40, 60, CV_8UC1, cv::Scalar(0)));
  CHECK(inputErrorOf([&] { loadMask(black, 60, 40); }).find("zero everywhere") != std::string::npos);
  CHECK(inputErrorOf([&] { loadMask((dir.path() / "none.png").string(), 60, 40); }).find("none.png") !=
        std::string::npos);
}

TEST_CASE("ImageEqualizer: none, global and CLAHE", "[frontend]") {
  const cv::Mat dull = ramp(256, 64, 100, 131);  // 32 grey levels in the middle
  double lo, hi;

  ImageEqualizer none(EqualizationMode::kNone, 3.0, 8);
  const cv::Mat same = none.apply(dull);
  CHECK(same.data == dull.data);  // not even a copy

  ImageEqualizer global(EqualizationMode::kGlobal, 3.0, 8);
  const cv::Mat spread = global.apply(dull);
  cv::minMaxLoc(spread, &lo, &hi);
  CHECK(lo <= 10.0);
  CHECK(hi >= 250.0);
  CHECK(cv::norm(dull, cv::NORM_INF) == 131.0);  // the input is untouched

  // CLAHE stretches contrast too, limited by the clip limit: a higher limit
  // stretches more.
  const auto range = [&](double clip) {
    ImageEqualizer clahe(EqualizationMode::kClahe, clip, 4);
    cv::minMaxLoc(clahe.apply(dull), &lo, &hi);
    return hi - lo;
  };
  const double low_clip = range(1.0), high_clip = range(8.0);
  CHECK(low_clip > 31.0);
  CHECK(high_clip > low_clip + 20.0);
  // CLAHE is local: a dark and a bright half (10 grey levels each) each get
  // their own mapping, so the dark half's brightest pixels end up above the
  // bright half's darkest ones. A global (monotonic) mapping keeps the
  // halves in order.
  cv::Mat halves(64, 256, CV_8UC1);
  ramp(128, 64, 20, 30).copyTo(halves(cv::Rect(0, 0, 128, 64)));
  ramp(128, 64, 200, 210).copyTo(halves(cv::Rect(128, 0, 128, 64)));
  const auto darkMaxMinusBrightMin = [&](const cv::Mat& image) {
    double dark_lo, dark_hi, bright_lo, bright_hi;
    cv::minMaxLoc(image(cv::Rect(32, 0, 64, 64)), &dark_lo, &dark_hi);  // tile centres, away from the seam
    cv::minMaxLoc(image(cv::Rect(160, 0, 64, 64)), &bright_lo, &bright_hi);
    return dark_hi - bright_lo;
  };
  ImageEqualizer clahe(EqualizationMode::kClahe, 40.0, 2);  // a 2 x 2 grid: one tile column per half
  CHECK(darkMaxMinusBrightMin(clahe.apply(halves)) > 20.0);
  CHECK(darkMaxMinusBrightMin(global.apply(halves)) < -20.0);

  CHECK_THROWS_AS(global.apply(cv::Mat(4, 4, CV_8UC3)), std::invalid_argument);
  CHECK_THROWS_AS(ImageEqualizer(EqualizationMode::kClahe, 0.0, 8), std::invalid_argument);
  CHECK_THROWS_AS(ImageEqualizer(EqualizationMode::kClahe, 2.0, 0), std::invalid_argument);
}

TEST_CASE("ImageLoader: checks the camera resolution, equalizes", "[frontend]") {
  TempDir dir;
  const std::string path = write(dir, "frame.png", ramp(64, 32, 100, 131));
  FrontendOptions options;
  options.equalization = EqualizationMode::kGlobal;
  ImageLoader loader(options, 64, 32);
  double lo, hi;
  cv::minMaxLoc(loader.load(path), &lo, &hi);
  CHECK(hi - lo >= 240.0);

  ImageLoader wrong_size(options, 640, 400);
  const std::string message = inputErrorOf([&] { wrong_size.load(path); });
  CHECK(message.find(path) != std::string::npos);
  CHECK(message.find("camera resolution is 640 x 400") != std::string::npos);

  ImageLoader any_size(FrontendOptions{});
  CHECK(any_size.load(path).size() == cv::Size(64, 32));
}

TEST_CASE("ImageLoader equalization keys from the config: mode, CLAHE clip limit and tiles", "[frontend][config][keys]") {
  using test::frontendOptionsFrom;
  auto contrast = [](const std::string& yaml, const cv::Mat& image) {
    ImageLoader loader(frontendOptionsFrom(yaml));
    double lo, hi;
    cv::minMaxLoc(loader.prepare(image, "test"), &lo, &hi);
    return hi - lo;
  };
  const cv::Mat dull = ramp(256, 64, 100, 131);
  CHECK(contrast("{}", dull) == 31.0);  // none: as decoded
  CHECK(contrast("equalization: global", dull) >= 240.0);
  const double clahe = contrast("equalization: clahe\nclahe_clip_limit: 1\nclahe_tile_size: 4", dull);
  CHECK(clahe > 31.0);
  CHECK(contrast("equalization: clahe\nclahe_clip_limit: 8\nclahe_tile_size: 4", dull) > clahe + 20.0);
  // Tiles: CLAHE maps each tile on its own, so halves of 10 grey levels each
  // overlap after it with one tile column per half, not with 32 per half.
  cv::Mat halves(64, 256, CV_8UC1);
  ramp(128, 64, 20, 30).copyTo(halves(cv::Rect(0, 0, 128, 64)));
  ramp(128, 64, 200, 210).copyTo(halves(cv::Rect(128, 0, 128, 64)));
  auto overlap = [&](const std::string& yaml) {
    ImageLoader loader(frontendOptionsFrom("equalization: clahe\nclahe_clip_limit: 40\n" + yaml));
    const cv::Mat out = loader.prepare(halves, "test");
    double dark_lo, dark_hi, bright_lo, bright_hi;
    cv::minMaxLoc(out(cv::Rect(32, 0, 64, 64)), &dark_lo, &dark_hi);
    cv::minMaxLoc(out(cv::Rect(160, 0, 64, 64)), &bright_lo, &bright_hi);
    return dark_hi - bright_lo;
  };
  CHECK(overlap("clahe_tile_size: 2") > 20.0);
  CHECK(overlap("clahe_tile_size: 64") < overlap("clahe_tile_size: 2") - 20.0);
}
