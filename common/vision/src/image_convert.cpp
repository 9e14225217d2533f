#include "vsgrasp/vision/image_convert.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <visp3/core/vpImageConvert.h>

namespace vsgrasp {

int bytes_per_pixel(int32_t fmt) {
  switch (fmt) {
    case image_t::PIXEL_FORMAT_GRAY: return 1;
    case image_t::PIXEL_FORMAT_RGB:
    case image_t::PIXEL_FORMAT_BGR: return 3;
    case image_t::PIXEL_FORMAT_MJPEG: return 0;
    default: return -1;
  }
}

std::string pixelformat_name(int32_t fmt) {
  switch (fmt) {
    case image_t::PIXEL_FORMAT_GRAY: return "GRAY";
    case image_t::PIXEL_FORMAT_RGB: return "RGB";
    case image_t::PIXEL_FORMAT_BGR: return "BGR";
    case image_t::PIXEL_FORMAT_MJPEG: return "MJPEG";
    default: break;
  }
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((static_cast<uint32_t>(fmt) >> (8 * i)) & 0xff);
    s += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  return "'" + s + "' (" + std::to_string(fmt) + ")";
}

int32_t pixelformat_from_name(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::toupper(c); });
  if (n == "GRAY" || n == "GREY" || n == "MONO8") return image_t::PIXEL_FORMAT_GRAY;
  if (n == "RGB" || n == "RGB8") return image_t::PIXEL_FORMAT_RGB;
  if (n == "BGR" || n == "BGR8") return image_t::PIXEL_FORMAT_BGR;
  if (n == "MJPEG" || n == "JPEG" || n == "MJPG") return image_t::PIXEL_FORMAT_MJPEG;
  throw ImageError("unknown pixel format '" + name + "' (expected GRAY, RGB, BGR or MJPEG)");
}

void validate_image(const image_t& img) {
  if (img.width <= 0 || img.height <= 0)
    throw ImageError("image size " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                     " is not positive");
  const int bpp = bytes_per_pixel(img.pixelformat);
  if (bpp < 0) throw ImageError("unsupported pixel format " + pixelformat_name(img.pixelformat));
  if (img.size < 0 || static_cast<std::size_t>(img.size) != img.data.size())
    throw ImageError("size field " + std::to_string(img.size) + " != " +
                     std::to_string(img.data.size()) + " data bytes");
  if (bpp == 0) {
    if (img.size == 0) throw ImageError("empty MJPEG frame");
    return;
  }
  const int64_t min_stride = static_cast<int64_t>(img.width) * bpp;
  if (img.row_stride < min_stride)
    throw ImageError("row_stride " + std::to_string(img.row_stride) + " < width x " +
                     std::to_string(bpp) + " = " + std::to_string(min_stride));
  const int64_t expected = static_cast<int64_t>(img.row_stride) * img.height;
  if (img.size != expected)
    throw ImageError(pixelformat_name(img.pixelformat) + " " + std::to_string(img.width) + "x" +
                     std::to_string(img.height) + " needs " + std::to_string(expected) +
                     " bytes (row_stride " + std::to_string(img.row_stride) + "), message has " +
                     std::to_string(img.size));
}

void validate_image(const image_t& img, int width, int height) {
  validate_image(img);
  if (img.width != width || img.height != height)
    throw ImageError("image is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                     ", expected " + std::to_string(width) + "x" + std::to_string(height));
}

namespace {
// A header over the message's bytes (no copy); valid while img lives.
cv::Mat raw_view(const image_t& img) {
  const int type = bytes_per_pixel(img.pixelformat) == 1 ? CV_8UC1 : CV_8UC3;
  return cv::Mat(img.height, img.width, type, const_cast<uint8_t*>(img.data.data()),
                 static_cast<std::size_t>(img.row_stride));
}

cv::Mat decode_jpeg(const image_t& img) {
  cv::Mat buf(1, img.size, CV_8UC1, const_cast<uint8_t*>(img.data.data()));
  cv::Mat out;
  try {
    out = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ImageError(std::string("MJPEG decode failed: ") + e.what());
  }
  if (out.empty()) throw ImageError("MJPEG frame could not be decoded");
  if (out.depth() != CV_8U || (out.channels() != 1 && out.channels() != 3))
    throw ImageError("MJPEG frame decodes to an unsupported type");
  if (out.cols != img.width || out.rows != img.height)
    throw ImageError("MJPEG frame is " + std::to_string(out.cols) + "x" + std::to_string(out.rows) +
                     " but the message says " + std::to_string(img.width) + "x" +
                     std::to_string(img.height));
  return out;
}
}  // namespace

cv::Mat to_mat(const image_t& img) {
  validate_image(img);
  switch (img.pixelformat) {
    case image_t::PIXEL_FORMAT_GRAY:
    case image_t::PIXEL_FORMAT_BGR: return raw_view(img).clone();
    case image_t::PIXEL_FORMAT_RGB: {
      cv::Mat out;
      cv::cvtColor(raw_view(img), out, cv::COLOR_RGB2BGR);
      return out;
    }
    default: return decode_jpeg(img);
  }
}

cv::Mat to_gray_mat(const image_t& img) {
  validate_image(img);
  if (img.pixelformat == image_t::PIXEL_FORMAT_GRAY) return raw_view(img).clone();
  cv::Mat out;
  if (img.pixelformat == image_t::PIXEL_FORMAT_RGB) {
    cv::cvtColor(raw_view(img), out, cv::COLOR_RGB2GRAY);
  } else if (img.pixelformat == image_t::PIXEL_FORMAT_BGR) {
    cv::cvtColor(raw_view(img), out, cv::COLOR_BGR2GRAY);
  } else {
    cv::Mat m = decode_jpeg(img);
    if (m.channels() == 1) return m;
    cv::cvtColor(m, out, cv::COLOR_BGR2GRAY);
  }
  return out;
}

cv::Mat to_bgr_mat(const image_t& img) {
  cv::Mat m = to_mat(img);
  if (m.channels() == 3) return m;
  cv::Mat out;
  cv::cvtColor(m, out, cv::COLOR_GRAY2BGR);
  return out;
}

image_t from_mat(const cv::Mat& mat, int32_t fmt, int64_t utime, int jpeg_quality) {
  if (mat.empty()) throw ImageError("empty image");
  if (mat.depth() != CV_8U || (mat.channels() != 1 && mat.channels() != 3))
    throw ImageError("from_mat needs CV_8UC1 or CV_8UC3, got type " + std::to_string(mat.type()));
  const int bpp = bytes_per_pixel(fmt);
  if (bpp < 0) throw ImageError("unsupported pixel format " + pixelformat_name(fmt));

  image_t img;
  img.utime = utime;
  img.width = mat.cols;
  img.height = mat.rows;
  img.pixelformat = fmt;
  img.nmetadata = 0;
  if (bpp == 0) {
    if (jpeg_quality < 1 || jpeg_quality > 100)
      throw ImageError("JPEG quality " + std::to_string(jpeg_quality) + " outside 1..100");
    std::vector<uint8_t> buf;
    if (!cv::imencode(".jpg", mat, buf, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality}))
      throw ImageError("JPEG encoding failed");
    img.row_stride = 0;
    img.data = std::move(buf);
  } else {
    cv::Mat conv;
    if (fmt == image_t::PIXEL_FORMAT_GRAY)
      conv = mat.channels() == 1 ? mat : [&] { cv::Mat g; cv::cvtColor(mat, g, cv::COLOR_BGR2GRAY); return g; }();
    else if (fmt == image_t::PIXEL_FORMAT_BGR)
      conv = mat.channels() == 3 ? mat : [&] { cv::Mat c; cv::cvtColor(mat, c, cv::COLOR_GRAY2BGR); return c; }();
    else
      cv::cvtColor(mat, conv, mat.channels() == 3 ? cv::COLOR_BGR2RGB : cv::COLOR_GRAY2RGB);
    img.row_stride = mat.cols * bpp;
    img.data.resize(static_cast<std::size_t>(img.row_stride) * mat.rows);
    for (int r = 0; r < mat.rows; ++r)
      std::memcpy(img.data.data() + static_cast<std::size_t>(r) * img.row_stride, conv.ptr(r),
                  static_cast<std::size_t>(img.row_stride));
  }
  img.size = static_cast<int32_t>(img.data.size());
  return img;
}

// ViSP's vpImageConvert between cv::Mat and vpImage: grey as it is, BGR to
// RGBa with the default alpha, and back.
void to_vp(const image_t& img, vpImage<unsigned char>& out) { vpImageConvert::convert(to_gray_mat(img), out); }

void to_vp(const image_t& img, vpImage<vpRGBa>& out) { vpImageConvert::convert(to_bgr_mat(img), out); }

image_t from_vp(const vpImage<unsigned char>& img, int32_t fmt, int64_t utime, int jpeg_quality) {
  cv::Mat m;
  vpImageConvert::convert(img, m, false);  // a header over the bitmap: from_mat copies
  return from_mat(m, fmt, utime, jpeg_quality);
}

image_t from_vp(const vpImage<vpRGBa>& img, int32_t fmt, int64_t utime, int jpeg_quality) {
  cv::Mat bgr;
  vpImageConvert::convert(img, bgr);
  return from_mat(bgr, fmt, utime, jpeg_quality);
}

}  // namespace vsgrasp
