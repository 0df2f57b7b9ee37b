// The PNG codec on bad files: truncated, bit-flipped and oversized PNGs give one InputError line naming
// the file, and libpng prints nothing of its own.
#include <cstdint>
#include <regex>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/perception/image.hpp"
#include "test_util.hpp"

namespace bestpick::io {
// The test speaks the modules around this one.
using namespace bestpick::perception;
namespace {

// The CRC of PNG chunks (ISO 3309, as PNG's specification gives it), to make well-formed chunks with bad contents.
std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffu;
  for (const unsigned char byte : bytes) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

void PutBigEndian(std::string& bytes, size_t at, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<char>((value >> (24 - 8 * i)) & 0xff);
}

// A valid PNG whose header declares another size (the CRC made to match, so only the size is wrong).
std::string WithDeclaredSize(std::string png, std::uint32_t width, std::uint32_t height) {
  // Signature (8), IHDR length (4), "IHDR" (4), width (4), height (4), ..., CRC after the 13 data bytes.
  PutBigEndian(png, 16, width);
  PutBigEndian(png, 20, height);
  PutBigEndian(png, 29, Crc32(png.substr(12, 17)));
  return png;
}

ImageU16 Ramp(int rows, int cols) {
  ImageU16 image(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) image(r, c) = static_cast<std::uint16_t>(r * 1000 + c * 37 + 255);
  return image;
}

// Reads `file` expecting an InputError: one line that starts with the file's path, matching `pattern`; libpng
// must print nothing.
template <typename Read>
void ExpectRefused(const Read& read, const std::string& file, const std::string& pattern) {
  ::testing::internal::CaptureStderr();
  try {
    read(file);
    ADD_FAILURE() << "expected an InputError for " << file;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
    EXPECT_TRUE(std::regex_search(message, std::regex(pattern))) << message << "\ndoes not match " << pattern;
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(PngCodec, RoundTripsExactlyAndReadsTheStoredCounts) {
  testing::ScratchDir dir;
  const ImageU16 depth = Ramp(31, 47);
  WritePng(depth, dir.file("d.png"));
  EXPECT_EQ(ReadDepthPng(dir.file("d.png")), depth);
  // The 8-bit reader of a 16-bit file keeps the high byte.
  const ImageU8 high = ReadGrayImage(dir.file("d.png"));
  for (int r = 0; r < depth.rows(); ++r)
    for (int c = 0; c < depth.cols(); ++c) ASSERT_EQ(high(r, c), depth(r, c) >> 8);
  // An 8-bit file is no depth map.
  ImageU8 grey(5, 7);
  grey.setConstant(200);
  WritePng(grey, dir.file("g.png"));
  EXPECT_EQ(ReadGrayImage(dir.file("g.png")), grey);
  ExpectRefused(ReadDepthPng, dir.file("g.png"), "expected a 16-bit single-channel depth image$");
}

TEST(PngCodec, RefusesTruncatedFlippedAndOversizedFilesInOneLine) {
  testing::ScratchDir dir;
  WritePng(Ramp(64, 64), dir.file("good.png"));
  const std::string good = ReadFile(dir.file("good.png"));
  // Truncated at every 7th byte, including inside the signature and the header.
  for (size_t length = 0; length < good.size(); length += 7) {
    dir.write("cut.png", good.substr(0, length));
    ExpectRefused(ReadDepthPng, dir.file("cut.png"), length < 8 ? "not a PNG file" : "not a readable PNG file");
    ExpectRefused(ReadGrayImage, dir.file("cut.png"), length < 8 ? "not a PNG file" : "not a readable PNG file");
  }
  // A flipped bit in the image data fails its CRC (libpng's "IDAT: CRC error", which it used to print itself).
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x10);
  dir.write("flipped.png", flipped);
  ExpectRefused(ReadDepthPng, dir.file("flipped.png"), "not a readable PNG file \\(.*\\)$");
  // 10^6 × 10^6 pixels declared in a 200-byte file: refused before anything is allocated.
  dir.write("huge.png", WithDeclaredSize(good, 1000000, 1000000));
  ExpectRefused(ReadDepthPng, dir.file("huge.png"), "not a readable PNG file");
  dir.write("wide.png", WithDeclaredSize(good, 19000, 19000));
  ExpectRefused(ReadDepthPng, dir.file("wide.png"), "more pixels than the limit of 100 M");
  // The fuzzer's 103-byte file whose colour profile inflated to 2 GB: its chunks are ignored, the file refused.
  ExpectRefused(ReadDepthPng,
                std::string(BESTPICK_SOURCE_DIR) + "/tests/fuzz/regressions/depth_png/iccp-inflates-to-2gb.png",
                "not a readable PNG file");
  // Not a file at all.
  ExpectRefused(ReadDepthPng, dir.path_string(), "no such image file");
  ExpectRefused(ReadGrayImage, dir.file("missing.png"), "no such image file");
}

}  // namespace
}  // namespace bestpick::io
