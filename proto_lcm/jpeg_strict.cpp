/// @file libjpeg with warnings as errors (see jpeg_strict.h).

#include "proto_lcm/jpeg_strict.h"

#include <jpeglib.h>

#include <csetjmp>
#include <cstdio>
#include <string>

#include "proto_lcm/image_decode.h"

namespace uvd::proto {
namespace {

// libjpeg's error manager, extended with a jump target: error_exit must not return, and a C++
// exception must not unwind through libjpeg's C frames, so errors and warnings longjmp back to
// decode_into, which owns no C++ objects.
struct StrictErrors {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void fail(j_common_ptr info) {
  auto* errors = reinterpret_cast<StrictErrors*>(info->err);
  errors->base.format_message(info, errors->message);
  std::longjmp(errors->jump, 1);
}

void on_message(j_common_ptr info, int level) {
  if (level < 0) fail(info);  // a warning: corrupt data or a premature end
}

// Decodes into *out (allocated once the header is read); false on any error or warning, with
// the message in errors. It owns no C++ objects, so the longjmp skips no destructor.
bool decode_into(jpeg_decompress_struct* info, StrictErrors* errors, const std::uint8_t* data,
                 std::size_t size, cv::Mat* out) {
  info->err = jpeg_std_error(&errors->base);
  errors->base.error_exit = fail;
  errors->base.emit_message = on_message;
  errors->message[0] = '\0';
  if (setjmp(errors->jump) != 0) {
    jpeg_destroy_decompress(info);
    return false;
  }
  jpeg_create_decompress(info);
  jpeg_mem_src(info, data, static_cast<unsigned long>(size));
  jpeg_read_header(info, TRUE);
  info->out_color_space = JCS_RGB;
  jpeg_start_decompress(info);
  out->create(static_cast<int>(info->output_height), static_cast<int>(info->output_width), CV_8UC3);
  while (info->output_scanline < info->output_height) {
    JSAMPROW row = out->ptr<JSAMPLE>(static_cast<int>(info->output_scanline));
    jpeg_read_scanlines(info, &row, 1);
  }
  jpeg_finish_decompress(info);
  jpeg_destroy_decompress(info);
  return true;
}

}  // namespace

cv::Mat decode_jpeg_strict(const std::uint8_t* data, std::size_t size) {
  jpeg_decompress_struct info{};
  StrictErrors errors{};
  cv::Mat rgb;
  if (!decode_into(&info, &errors, data, size, &rgb)) {
    throw DecodeError(std::string("jpeg: corrupt (") + errors.message + ")");
  }
  return rgb;
}

}  // namespace uvd::proto
