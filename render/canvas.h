// render/canvas.h — a small drawing surface for scenario renderers (Cairo underneath), PNG output,
// and an animated-GIF writer (giflib). No LibTorch, no scenario knowledge.
//
// Scenarios draw themselves through Env::Render(Canvas&) in world coordinates: SetView maps a
// world rectangle onto the image (y pointing up, aspect kept, centred). Text sizes and line widths
// are in pixels so a drawing reads the same at any world scale.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;
struct GifFileType;

namespace infobot::render {

struct Rgb {
  double r = 0, g = 0, b = 0;
};

class Canvas {
 public:
  Canvas(int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Maps the world rectangle [x0, x1] x [y0, y1] onto the image, y up, keeping the aspect ratio.
  void SetView(double x0, double y0, double x1, double y1);
  // Image coordinates (pixels, y down) of a world point.
  void ToPixels(double x, double y, double* px, double* py) const;
  double scale() const { return scale_; }  // pixels per world unit

  void Clear(Rgb colour);
  void Circle(double x, double y, double radius, Rgb fill, double alpha = 1.0);
  void CircleOutline(double x, double y, double radius, Rgb stroke, double width_px, double alpha = 1.0);
  // xy holds n points (x0, y0, x1, y1, ...).
  void Polygon(const double* xy, int n, Rgb fill, double alpha = 1.0);
  void Rect(double x0, double y0, double x1, double y1, Rgb fill, double alpha = 1.0);
  void Line(double x0, double y0, double x1, double y1, Rgb colour, double width_px, bool dashed = false);
  // Text anchored at a world point (centred on it), or at a pixel position (left, baseline).
  void Text(double x, double y, const std::string& text, double size_px, Rgb colour);
  void TextPx(double px, double py, const std::string& text, double size_px, Rgb colour);

  // Drawing commands, for viewers that redraw a scene elsewhere (runner/replay.cpp's HTML page):
  // while `out` is set, every primitive also appends one command to it, in image pixels (y down),
  // as a JSON array (colours "#rrggbb", lengths rounded to 0.1 px):
  //   ["C", colour]                                  Clear
  //   ["c", x, y, r, colour, alpha]                  Circle (filled)
  //   ["o", x, y, r, colour, width, alpha]           CircleOutline
  //   ["p", [x0, y0, x1, y1, ...], colour, alpha]    Polygon and Rect (filled)
  //   ["l", x0, y0, x1, y1, colour, width, dashed]   Line (dashed 0 | 1; dash 4 px on, 3 off)
  //   ["t", x, y, text, size, colour, centred]       Text (centred 1: centred on x, y) and TextPx
  //                                                  (centred 0: left end of the baseline at x, y)
  // Text is bold sans-serif at `size` pixels. nullptr stops recording.
  void Record(std::vector<std::string>* out) { record_ = out; }

  // Writes the image as PNG; a RuntimeError naming the path when it cannot.
  void WritePng(const std::string& path) const;
  // Packed RGB bytes, row after row (for the GIF writer and tests).
  std::vector<uint8_t> Rgb8() const;

 private:
  int width_, height_;
  cairo_surface_t* surface_;
  cairo_t* cr_;
  double scale_ = 1, ox_ = 0, oy_ = 0;  // pixel = (ox + scale * x, oy - scale * y)
  std::vector<std::string>* record_ = nullptr;  // Record(): the commands drawn since
  void DrawText(double px, double py, const std::string& text, double size_px, Rgb colour);
  void FillPath(const double* pxy, int n, Rgb fill, double alpha);  // pixel coordinates
};

// An animated GIF, written frame by frame (a fixed 252-colour palette: 6 x 7 x 6 levels of R, G, B;
// no dithering). Loops forever. Errors are RuntimeErrors naming the path.
class GifWriter {
 public:
  GifWriter(const std::string& path, int width, int height, int delay_centiseconds);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  void AddFrame(const Canvas& canvas);
  void Close();  // also called by the destructor (which swallows errors)
  int frames() const { return frames_; }

 private:
  void Fail(const std::string& what, int code);
  std::string path_;
  int width_, height_, delay_;
  GifFileType* gif_ = nullptr;
  int frames_ = 0;
  std::vector<uint8_t> row_;
};

}  // namespace infobot::render
