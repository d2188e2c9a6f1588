// render/canvas.cpp — see canvas.h.
#include "render/canvas.h"

#include <cairo.h>
#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/json_reader.h"

namespace infobot::render {

namespace {

// The recorded commands' number and colour formats (canvas.h, Record).
std::string Num(double v) {
  char b[32];
  // JSON has no NaN or infinity, and a diverged state must not break a whole page: clamped.
  if (!std::isfinite(v)) v = 0;
  v = std::clamp(v, -1e6, 1e6);
  const double r = std::round(v * 10) / 10;
  std::snprintf(b, sizeof(b), "%.1f", r == 0 ? 0.0 : r);  // no "-0.0"
  std::string s = b;
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

std::string Alpha(double a) {
  char b[16];
  std::snprintf(b, sizeof(b), "%.3g", std::isfinite(a) ? std::clamp(a, 0.0, 1.0) : 1.0);
  return b;
}

std::string Hex(Rgb c) {
  auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  char b[16];
  std::snprintf(b, sizeof(b), "\"#%02x%02x%02x\"", byte(c.r), byte(c.g), byte(c.b));
  return b;
}

}  // namespace

Canvas::Canvas(int width, int height) : width_(width), height_(height) {
  INFOBOT_CHECK(width > 0 && height > 0);
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cr_ = cairo_create(surface_);
  SetView(0, 0, width, height);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::SetView(double x0, double y0, double x1, double y1) {
  INFOBOT_CHECK(x1 > x0 && y1 > y0);
  scale_ = std::min(width_ / (x1 - x0), height_ / (y1 - y0));
  ox_ = 0.5 * width_ - scale_ * 0.5 * (x0 + x1);
  oy_ = 0.5 * height_ + scale_ * 0.5 * (y0 + y1);
}

void Canvas::ToPixels(double x, double y, double* px, double* py) const {
  *px = ox_ + scale_ * x;
  *py = oy_ - scale_ * y;
}

void Canvas::Clear(Rgb c) {
  cairo_set_source_rgb(cr_, c.r, c.g, c.b);
  cairo_paint(cr_);
  if (record_) record_->push_back("[\"C\"," + Hex(c) + "]");
}

void Canvas::Circle(double x, double y, double radius, Rgb c, double alpha) {
  double px, py;
  ToPixels(x, y, &px, &py);
  cairo_new_path(cr_);
  cairo_arc(cr_, px, py, radius * scale_, 0, 2 * M_PI);
  cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
  cairo_fill(cr_);
  if (record_)
    record_->push_back("[\"c\"," + Num(px) + "," + Num(py) + "," + Num(radius * scale_) + "," + Hex(c) + "," +
                       Alpha(alpha) + "]");
}

void Canvas::CircleOutline(double x, double y, double radius, Rgb c, double width_px, double alpha) {
  double px, py;
  ToPixels(x, y, &px, &py);
  cairo_new_path(cr_);
  cairo_arc(cr_, px, py, radius * scale_, 0, 2 * M_PI);
  cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
  cairo_set_line_width(cr_, width_px);
  cairo_stroke(cr_);
  if (record_)
    record_->push_back("[\"o\"," + Num(px) + "," + Num(py) + "," + Num(radius * scale_) + "," + Hex(c) + "," +
                       Num(width_px) + "," + Alpha(alpha) + "]");
}

void Canvas::FillPath(const double* pxy, int n, Rgb c, double alpha) {
  cairo_new_path(cr_);
  for (int k = 0; k < n; ++k) {
    if (k == 0)
      cairo_move_to(cr_, pxy[0], pxy[1]);
    else
      cairo_line_to(cr_, pxy[2 * k], pxy[2 * k + 1]);
  }
  cairo_close_path(cr_);
  cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
  cairo_fill(cr_);
  if (record_) {
    std::string cmd = "[\"p\",[";
    for (int k = 0; k < 2 * n; ++k) cmd += (k ? "," : "") + Num(pxy[k]);
    record_->push_back(cmd + "]," + Hex(c) + "," + Alpha(alpha) + "]");
  }
}

void Canvas::Polygon(const double* xy, int n, Rgb c, double alpha) {
  std::vector<double> pxy(2 * static_cast<size_t>(std::max(n, 0)));
  for (int k = 0; k < n; ++k) ToPixels(xy[2 * k], xy[2 * k + 1], &pxy[2 * k], &pxy[2 * k + 1]);
  FillPath(pxy.data(), n, c, alpha);
}

void Canvas::Rect(double x0, double y0, double x1, double y1, Rgb c, double alpha) {
  const double xy[8] = {x0, y0, x1, y0, x1, y1, x0, y1};
  Polygon(xy, 4, c, alpha);
}

void Canvas::Line(double x0, double y0, double x1, double y1, Rgb c, double width_px, bool dashed) {
  double a, b, d, e;
  ToPixels(x0, y0, &a, &b);
  ToPixels(x1, y1, &d, &e);
  cairo_new_path(cr_);
  cairo_move_to(cr_, a, b);
  cairo_line_to(cr_, d, e);
  cairo_set_source_rgb(cr_, c.r, c.g, c.b);
  cairo_set_line_width(cr_, width_px);
  const double dash[2] = {4.0, 3.0};
  cairo_set_dash(cr_, dash, dashed ? 2 : 0, 0);
  cairo_stroke(cr_);
  cairo_set_dash(cr_, dash, 0, 0);
  if (record_)
    record_->push_back("[\"l\"," + Num(a) + "," + Num(b) + "," + Num(d) + "," + Num(e) + "," + Hex(c) + "," +
                       Num(width_px) + "," + (dashed ? "1" : "0") + "]");
}

void Canvas::Text(double x, double y, const std::string& text, double size_px, Rgb c) {
  double px, py;
  ToPixels(x, y, &px, &py);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr_, size_px);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, text.c_str(), &ext);
  DrawText(px - ext.width / 2 - ext.x_bearing, py - ext.height / 2 - ext.y_bearing, text, size_px, c);
  if (record_)
    record_->push_back("[\"t\"," + Num(px) + "," + Num(py) + "," + Json(text).dump(-1, ' ', false, Json::error_handler_t::replace) +
                       "," + Num(size_px) + "," + Hex(c) + ",1]");
}

void Canvas::TextPx(double px, double py, const std::string& text, double size_px, Rgb c) {
  DrawText(px, py, text, size_px, c);
  if (record_)
    record_->push_back("[\"t\"," + Num(px) + "," + Num(py) + "," + Json(text).dump(-1, ' ', false, Json::error_handler_t::replace) +
                       "," + Num(size_px) + "," + Hex(c) + ",0]");
}

void Canvas::DrawText(double px, double py, const std::string& text, double size_px, Rgb c) {
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr_, size_px);
  cairo_set_source_rgb(cr_, c.r, c.g, c.b);
  cairo_move_to(cr_, px, py);
  cairo_show_text(cr_, text.c_str());
  cairo_new_path(cr_);
}

void Canvas::WritePng(const std::string& path) const {
  cairo_surface_flush(surface_);
  const cairo_status_t st = cairo_surface_write_to_png(surface_, path.c_str());
  if (st != CAIRO_STATUS_SUCCESS)
    throw RuntimeError("cannot write PNG '" + path + "': " + cairo_status_to_string(st));
}

std::vector<uint8_t> Canvas::Rgb8() const {
  cairo_surface_flush(surface_);
  const unsigned char* data = cairo_image_surface_get_data(surface_);
  const int stride = cairo_image_surface_get_stride(surface_);
  std::vector<uint8_t> out(static_cast<size_t>(width_) * height_ * 3);
  for (int y = 0; y < height_; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
    for (int x = 0; x < width_; ++x) {
      const uint32_t p = row[x];  // CAIRO_FORMAT_RGB24: 0x00RRGGBB in native endianness
      uint8_t* o = &out[(static_cast<size_t>(y) * width_ + x) * 3];
      o[0] = static_cast<uint8_t>(p >> 16);
      o[1] = static_cast<uint8_t>(p >> 8);
      o[2] = static_cast<uint8_t>(p);
    }
  }
  return out;
}

// ---- GIF ----

namespace {
constexpr int kLevels[3] = {6, 7, 6};
inline int Level(uint8_t v, int levels) { return (v * (levels - 1) + 127) / 255; }
}  // namespace

GifWriter::GifWriter(const std::string& path, int width, int height, int delay_centiseconds)
    : path_(path), width_(width), height_(height), delay_(delay_centiseconds), row_(width) {
  int err = 0;
  gif_ = EGifOpenFileName(path.c_str(), false, &err);
  if (!gif_) throw RuntimeError("cannot write GIF '" + path + "': " + GifErrorString(err));
  EGifSetGifVersion(gif_, true);
  GifColorType colours[256] = {};
  int k = 0;
  for (int r = 0; r < kLevels[0]; ++r)
    for (int g = 0; g < kLevels[1]; ++g)
      for (int b = 0; b < kLevels[2]; ++b, ++k) {
        colours[k].Red = static_cast<GifByteType>(r * 255 / (kLevels[0] - 1));
        colours[k].Green = static_cast<GifByteType>(g * 255 / (kLevels[1] - 1));
        colours[k].Blue = static_cast<GifByteType>(b * 255 / (kLevels[2] - 1));
      }
  ColorMapObject* map = GifMakeMapObject(256, colours);
  const int rc = EGifPutScreenDesc(gif_, width, height, 8, 0, map);
  GifFreeMapObject(map);
  if (rc != GIF_OK) Fail("screen descriptor", gif_->Error);
  // NETSCAPE2.0 application extension: loop forever.
  GifByteType app[11] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
  GifByteType loop[3] = {1, 0, 0};
  if (EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE) != GIF_OK ||
      EGifPutExtensionBlock(gif_, 11, app) != GIF_OK || EGifPutExtensionBlock(gif_, 3, loop) != GIF_OK ||
      EGifPutExtensionTrailer(gif_) != GIF_OK)
    Fail("loop extension", gif_->Error);
}

GifWriter::~GifWriter() {
  try {
    Close();
  } catch (...) {
  }
}

void GifWriter::Fail(const std::string& what, int code) {
  int err = 0;
  if (gif_) EGifCloseFile(gif_, &err);
  gif_ = nullptr;
  throw RuntimeError("cannot write GIF '" + path_ + "' (" + what + "): " + GifErrorString(code));
}

void GifWriter::AddFrame(const Canvas& canvas) {
  INFOBOT_CHECK(gif_ != nullptr);
  INFOBOT_CHECK(canvas.width() == width_ && canvas.height() == height_);
  GraphicsControlBlock gcb;
  gcb.DisposalMode = DISPOSAL_UNSPECIFIED;
  gcb.UserInputFlag = false;
  gcb.DelayTime = delay_;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType ext[4];
  EGifGCBToExtension(&gcb, ext);
  if (EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, 4, ext) != GIF_OK) Fail("frame delay", gif_->Error);
  if (EGifPutImageDesc(gif_, 0, 0, width_, height_, false, nullptr) != GIF_OK) Fail("image descriptor", gif_->Error);
  const std::vector<uint8_t> rgb = canvas.Rgb8();
  for (int y = 0; y < height_; ++y) {
    const uint8_t* p = &rgb[static_cast<size_t>(y) * width_ * 3];
    for (int x = 0; x < width_; ++x, p += 3)
      row_[x] = static_cast<GifByteType>((Level(p[0], kLevels[0]) * kLevels[1] + Level(p[1], kLevels[1])) * kLevels[2] +
                                         Level(p[2], kLevels[2]));
    if (EGifPutLine(gif_, row_.data(), width_) != GIF_OK) Fail("pixels", gif_->Error);
  }
  ++frames_;
}

void GifWriter::Close() {
  if (!gif_) return;
  int err = 0;
  GifFileType* g = gif_;
  gif_ = nullptr;
  if (EGifCloseFile(g, &err) != GIF_OK) throw RuntimeError("cannot finish GIF '" + path_ + "': " + GifErrorString(err));
}

}  // namespace infobot::render
