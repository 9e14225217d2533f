#pragma once
// Conversions between vsgrasp::image_t (bot_core.image_t layout), OpenCV
// cv::Mat and ViSP vpImage. OpenCV convention throughout: 3-channel Mats are
// BGR. Every reader validates the message first and throws ImageError with
// the reason, so that a process can count and drop a bad frame.
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

#include "vsgrasp/image_t.hpp"

namespace vsgrasp {

class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bytes per pixel of a raw format (1 or 3), 0 for MJPEG, -1 if unsupported.
int bytes_per_pixel(int32_t pixelformat);
// "GRAY", "RGB", "BGR", "MJPEG" or the FourCC as text.
std::string pixelformat_name(int32_t pixelformat);
// Inverse of pixelformat_name (case-insensitive; "GREY" and "JPEG" accepted);
// throws ImageError for anything else.
int32_t pixelformat_from_name(const std::string& name);

// Throws ImageError unless the message is self-consistent: positive size,
// supported format, row_stride >= width * bpp, size == row_stride * height
// (raw) and data.size() == size.
void validate_image(const image_t& img);
// As validate_image, and also requires the given width and height.
void validate_image(const image_t& img, int width, int height);

// Decodes to CV_8UC1 (GRAY, or a grey JPEG) or CV_8UC3 BGR. Always a copy.
cv::Mat to_mat(const image_t& img);
// Decodes and converts to CV_8UC1 grey / CV_8UC3 BGR whatever the format.
cv::Mat to_gray_mat(const image_t& img);
cv::Mat to_bgr_mat(const image_t& img);

// Encodes a CV_8UC1 or CV_8UC3 (BGR) Mat in the given format. Grey input to a
// colour format is replicated; colour input to GRAY is converted.
// jpeg_quality (1..100) is used for MJPEG only.
image_t from_mat(const cv::Mat& mat, int32_t pixelformat, int64_t utime, int jpeg_quality = 90);

void to_vp(const image_t& img, vpImage<unsigned char>& out);
void to_vp(const image_t& img, vpImage<vpRGBa>& out);
image_t from_vp(const vpImage<unsigned char>& img, int32_t pixelformat, int64_t utime,
                int jpeg_quality = 90);
image_t from_vp(const vpImage<vpRGBa>& img, int32_t pixelformat, int64_t utime,
                int jpeg_quality = 90);

}  // namespace vsgrasp
