#include "io/png_codec_internal.hpp"

#include <csetjmp>
#include <cstring>
#include <memory>
#include <vector>

#include <png.h>
#include <zlib.h>

#include "bestpick/core/error.hpp"

namespace bestpick::io::png {

using perception::Image;
namespace {

// libpng reports through callbacks: errors must not return (we longjmp back to the caller's setjmp), and its
// default handlers print to stderr, which a one-line command-line error must not have before it.
struct Messages {
  std::string error;
};

[[noreturn]] void OnError(png_structp png, png_const_charp message) {
  auto* messages = static_cast<Messages*>(png_get_error_ptr(png));
  messages->error = message != nullptr ? message : "unknown error";
  png_longjmp(png, 1);
}

void OnWarning(png_structp, png_const_charp) {}  // silenced: a benign chunk problem is no concern of the user

struct Cursor {
  const std::string* bytes;
  size_t offset;
};

void ReadFromMemory(png_structp png, png_bytep out, png_size_t length) {
  auto* cursor = static_cast<Cursor*>(png_get_io_ptr(png));
  if (length > cursor->bytes->size() - cursor->offset) png_error(png, "the file ends early");
  std::memcpy(out, cursor->bytes->data() + cursor->offset, length);
  cursor->offset += length;
}

void WriteToMemory(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}

void FlushNothing(png_structp) {}

// Bounds on what a file can make the decoder do: its size, and no text or colour-profile chunks, which are
// compressed and which the fuzzer inflated to 2 GB (an iCCP of 100 bytes). Their pixels are all we read.
void LimitDecoder(png_structp png) {
  png_set_user_limits(png, kMaxPngSide, kMaxPngSide);
  png_set_chunk_malloc_max(png, 1 << 20);
  png_set_chunk_cache_max(png, 128);
  static const png_byte kIgnored[] = {'i', 'C', 'C', 'P', 0,   'z', 'T', 'X', 't', 0,   'i', 'T', 'X',
                                      't', 0,   't', 'E', 'X', 't', 0,   's', 'P', 'L', 'T', 0};
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, kIgnored, 5);
}

// What the reader does to the stored pixels.
enum class Target { kGray8, kGray16Exact };

// Everything the codec fills between setjmp and a possible longjmp back to it lives here, behind a pointer that
// does not change: automatic objects modified after setjmp have indeterminate values once it returns again.
template <typename Pixel>
struct CodecState {
  Messages messages;
  Cursor cursor{nullptr, 0};
  Image<Pixel> image;
  std::vector<png_bytep> rows;
  std::string bytes;
  bool wrong_kind = false;
};

template <typename Pixel>
Image<Pixel> Decode(const std::string& bytes, const std::string& where, Target target) {
  if (!LooksLikePng(bytes)) throw InputError(where + ": not a PNG file");
  const auto state = std::make_unique<CodecState<Pixel>>();
  state->cursor.bytes = &bytes;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state->messages, OnError, OnWarning);
  if (png == nullptr) throw Error(where + ": cannot start the PNG decoder");
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(where + ": not a readable PNG file (" + state->messages.error + ")");
  }
  if (info == nullptr) png_error(png, "out of memory");
  LimitDecoder(png);
  png_set_read_fn(png, &state->cursor, ReadFromMemory);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info), color_type = png_get_color_type(png, info);
  if (static_cast<double>(width) * height > kMaxPngPixels) png_error(png, "more pixels than the limit of 100 M");
  if (target == Target::kGray16Exact) {
    // A depth map is counts: no conversion may touch them.
    state->wrong_kind = bit_depth != 16 || color_type != PNG_COLOR_TYPE_GRAY;
    png_set_swap(png);  // PNG stores big-endian
  } else {
    png_set_expand(png);  // palette to RGB, 1-, 2-, 4-bit grey to 8 bits, transparency to alpha
    png_set_strip_16(png);
    png_set_strip_alpha(png);
    if (color_type & PNG_COLOR_MASK_COLOR) png_set_rgb_to_gray_fixed(png, 1, 29900, 58700);  // BT.601, as OpenCV
  }
  if (!state->wrong_kind) {
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    if (png_get_rowbytes(png, info) != static_cast<size_t>(width) * sizeof(Pixel))
      png_error(png, "unexpected row layout");
    state->image.resize(height, width);
    state->rows.resize(height);
    for (png_uint_32 r = 0; r < height; ++r) state->rows[r] = reinterpret_cast<png_bytep>(state->image.row(r).data());
    png_read_image(png, state->rows.data());
    png_read_end(png, nullptr);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (state->wrong_kind) throw InputError(where + ": expected a 16-bit single-channel depth image");
  return std::move(state->image);
}

PngHeader ReadHeader(const std::string& bytes, const std::string& where) {
  if (!LooksLikePng(bytes)) throw InputError(where + ": not a PNG file");
  const auto state = std::make_unique<CodecState<std::uint8_t>>();
  state->cursor.bytes = &bytes;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state->messages, OnError, OnWarning);
  if (png == nullptr) throw Error(where + ": cannot start the PNG decoder");
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(where + ": not a readable PNG file (" + state->messages.error + ")");
  }
  if (info == nullptr) png_error(png, "out of memory");
  LimitDecoder(png);
  png_set_read_fn(png, &state->cursor, ReadFromMemory);
  png_read_info(png, info);
  PngHeader header;
  header.width = static_cast<int>(png_get_image_width(png, info));
  header.height = static_cast<int>(png_get_image_height(png, info));
  header.bit_depth = png_get_bit_depth(png, info);
  header.grey = png_get_color_type(png, info) == PNG_COLOR_TYPE_GRAY;
  png_destroy_read_struct(&png, &info, nullptr);
  return header;
}

template <typename Pixel>
std::string Encode(const Image<Pixel>& image, const std::string& where) {
  if (image.rows() == 0 || image.cols() == 0) throw InputError(where + ": cannot write an empty image");
  const auto state = std::make_unique<CodecState<Pixel>>();
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state->messages, OnError, OnWarning);
  if (png == nullptr) throw Error(where + ": cannot start the PNG encoder");
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(where + ": cannot encode the PNG (" + state->messages.error + ")");
  }
  if (info == nullptr) png_error(png, "out of memory");
  png_set_write_fn(png, &state->bytes, WriteToMemory, FlushNothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols()), static_cast<png_uint_32>(image.rows()),
               8 * sizeof(Pixel), PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // The settings OpenCV's encoder uses by default (sub filter, fastest level, run-length strategy): fast, and the
  // files it wrote before, the shipped demo pile among them, come out byte for byte the same.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  png_write_info(png, info);
  if (sizeof(Pixel) == 2) png_set_swap(png);
  state->rows.resize(image.rows());
  for (Eigen::Index r = 0; r < image.rows(); ++r)
    state->rows[r] = const_cast<png_bytep>(reinterpret_cast<const unsigned char*>(image.row(r).data()));
  png_write_image(png, state->rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::move(state->bytes);
}

}  // namespace

bool LooksLikePng(const std::string& bytes) {
  return bytes.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) == 0;
}

ImageU8 DecodeGrayPng(const std::string& bytes, const std::string& where) {
  return Decode<std::uint8_t>(bytes, where, Target::kGray8);
}

ImageU16 DecodeDepthPng(const std::string& bytes, const std::string& where) {
  return Decode<std::uint16_t>(bytes, where, Target::kGray16Exact);
}

PngHeader DecodePngHeader(const std::string& bytes, const std::string& where) { return ReadHeader(bytes, where); }

std::string EncodePng(const ImageU8& image, const std::string& where) { return Encode(image, where); }
std::string EncodePng(const ImageU16& image, const std::string& where) { return Encode(image, where); }

}  // namespace bestpick::io::png
