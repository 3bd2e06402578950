// The furniture around a picture: title, legend (colour bars with ticks, swatches), scale bar and
// axes indicator. Legend items are laid out left to right in rows below the scene, wrapping when
// a row is full; the same layout pass both measures (legendHeight) and draws (drawLegend), so the
// picture's height is known before it is allocated. Sizes follow Style::fontPx, which scales with
// the picture width, so a 800 px and a 3000 px picture look alike.

#include "layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "canvas.h"

namespace voxnav::detail {
namespace {

int px(double v) { return static_cast<int>(std::lround(v)); }

struct Item {
  int w = 0, h = 0;
  std::function<void(Image&, int, int)> draw;  // top-left corner
};

double niceStep(double raw) {
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * p >= raw * 0.999) return m * p;
  }
  return 10.0 * p;
}

Item scaleBarItem(double ppm, int width, const Style& st) {
  const double maxLen = std::clamp(0.22 * width, 80.0, 420.0);
  static const double kLengths[] = {0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000};
  double metres = kLengths[0];
  for (double L : kLengths) {
    if (L * ppm <= maxLen) metres = L;
  }
  const int len = std::max(4, px(metres * ppm));
  const int barH = std::max(4, px(st.fontPx * 0.5));
  const std::string label = formatNumber(metres, metres) + " m";
  const TextBox tb = measureText(label, st.fontPx * 0.9);
  Item it;
  it.w = len + tb.width / 2 + 2;
  it.h = barH + px(st.fontPx * 0.5) + tb.ascent + tb.descent;
  it.draw = [=](Image& img, int x, int y) {
    // Four alternating segments, like a map's scale bar.
    const int segments = 4;
    for (int s = 0; s < segments; ++s) {
      const int a = x + len * s / segments, b = x + len * (s + 1) / segments;
      fillRect(img, a, y, b, y + barH, s % 2 == 0 ? st.text : Rgb{255, 255, 255});
    }
    strokeRect(img, x, y, x + len + 1, y + barH, st.text);
    const int base = y + barH + px(st.fontPx * 0.4) + tb.ascent;
    const TextBox zero = measureText("0", st.fontPx * 0.9);
    drawText(img, "0", x - zero.width / 2, base, st.fontPx * 0.9, st.text);
    drawText(img, label, x + len - tb.width / 2, base, st.fontPx * 0.9, st.text);
  };
  return it;
}

Item colourBarItem(const ColourBar& bar, int width, const Style& st) {
  const int len = px(std::clamp(0.28 * width, 150.0, 460.0));
  const int barH = std::max(6, px(st.fontPx * 0.9));
  const double tickFont = st.fontPx * 0.85;
  const double lo = bar.min, hi = bar.max;
  const double span = hi - lo;
  const double step = niceStep(span / 4.0);

  // Tick labels: both ends, and the nice values between them that do not crowd the ends.
  struct Tick {
    double pos;  // 0..1 along the bar
    std::string text;
    int w;
  };
  std::vector<Tick> ticks;
  auto addEnd = [&](double value) {  // the ends show their own value (up to two decimals)
    const double t = span > 0 ? (value - lo) / span : 0.5;
    const std::string s = formatShort(value);
    ticks.push_back({t, s, measureText(s, tickFont).width});
  };
  addEnd(lo);
  if (span > 0) {
    addEnd(hi);
    const int gapPx = px(st.fontPx);
    for (double v = std::ceil(lo / step) * step; v < hi - 1e-9 * span; v += step) {
      const double t = (v - lo) / span;
      const std::string s = formatNumber(v, step);
      const int w = measureText(s, tickFont).width;
      bool fits = true;
      for (const Tick& o : ticks) {
        if (std::abs((t - o.pos) * len) < (w + o.w) / 2.0 + gapPx) fits = false;
      }
      if (fits) ticks.push_back({t, s, w});
    }
  }
  int overhangL = 0, overhangR = 0;
  for (const Tick& t : ticks) {
    overhangL = std::max(overhangL, t.w / 2 - px(t.pos * len));
    overhangR = std::max(overhangR, t.w / 2 - px((1.0 - t.pos) * len));
  }
  const TextBox nameBox = measureText(bar.name, st.fontPx);
  const TextBox tickBox = measureText("0123456789", tickFont);
  const int nameH = bar.name.empty() ? 0 : nameBox.ascent + nameBox.descent + px(st.fontPx * 0.3);
  Item it;
  it.w = std::max(len + overhangL + overhangR, nameBox.width);
  it.h = nameH + barH + px(st.fontPx * 0.45) + tickBox.ascent + tickBox.descent;
  const std::array<Rgb, 256>* table = &colourMapTable(bar.map);
  it.draw = [=](Image& img, int x, int y) {
    if (!bar.name.empty()) drawText(img, bar.name, x, y + nameBox.ascent, st.fontPx, st.text);
    const int bx = x + overhangL, by = y + nameH;
    for (int i = 0; i < len; ++i) {
      const double t = len > 1 ? i / static_cast<double>(len - 1) : 0.5;
      fillRect(img, bx + i, by, bx + i + 1, by + barH, (*table)[static_cast<std::size_t>(px(t * 255.0))]);
    }
    strokeRect(img, bx - 1, by - 1, bx + len + 1, by + barH + 1, st.text);
    const int tickLen = std::max(3, px(st.fontPx * 0.3));
    const int base = by + barH + px(st.fontPx * 0.45) + tickBox.ascent;
    for (const Tick& t : ticks) {
      const int tx = bx + std::min(len - 1, px(t.pos * (len - 1)));
      fillRect(img, tx, by + barH, tx + 1, by + barH + tickLen, st.text);
      drawText(img, t.text, tx - t.w / 2, base, tickFont, st.text);
    }
  };
  return it;
}

Item swatchItem(const Swatch& sw, const Style& st) {
  const int side = std::max(6, px(st.fontPx * 1.1));
  const TextBox tb = measureText(sw.name, st.fontPx);
  Item it;
  it.w = side + px(st.fontPx * 0.5) + tb.width;
  it.h = std::max(side, tb.ascent + tb.descent);
  it.draw = [=](Image& img, int x, int y) {
    for (int j = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i) {
        const bool stripe = sw.hatched && ((i + j) % 6) < 2;
        if (img.contains(x + i, y + j)) img.at(x + i, y + j) = stripe ? scaled(sw.colour, 0.8) : sw.colour;
      }
    }
    strokeRect(img, x, y, x + side, y + side, scaled(st.text, 1.6));
    drawText(img, sw.name, x + side + px(st.fontPx * 0.5), y + side / 2 + tb.ascent / 2, st.fontPx, st.text);
  };
  return it;
}

Item axesItem(const Style& st) {
  const int len = px(st.fontPx * 2.2);
  const TextBox tb = measureText("x", st.fontPx * 0.9);
  const int h = len + tb.ascent + px(st.fontPx * 0.4);
  Item it;
  it.w = len + tb.width + px(st.fontPx * 0.6);
  it.h = h;
  it.draw = [=](Image& img, int x, int y) {
    const Eigen::Vector2d o(x + 2.0, y + h - 2.0);
    const double head = st.fontPx * 0.45;
    const Eigen::Vector2d ex = o + Eigen::Vector2d(len, 0), ey = o + Eigen::Vector2d(0, -len);
    drawPolyline(img, {o, ex - Eigen::Vector2d(head, 0)}, st.text, std::max(1.5, st.fontPx / 10));
    drawPolyline(img, {o, ey + Eigen::Vector2d(0, head)}, st.text, std::max(1.5, st.fontPx / 10));
    fillTriangle(img, ex, ex + Eigen::Vector2d(-head * 1.6, -head * 0.7), ex + Eigen::Vector2d(-head * 1.6, head * 0.7),
                 st.text);
    fillTriangle(img, ey, ey + Eigen::Vector2d(-head * 0.7, head * 1.6), ey + Eigen::Vector2d(head * 0.7, head * 1.6),
                 st.text);
    drawText(img, "x", px(ex.x() + st.fontPx * 0.3), px(ex.y() + tb.ascent / 2.0), st.fontPx * 0.9, st.text);
    drawText(img, "y", px(ey.x() + st.fontPx * 0.35), px(ey.y() + tb.ascent), st.fontPx * 0.9, st.text);
  };
  return it;
}

std::vector<Item> items(const Legend& legend, int width, const Style& st) {
  std::vector<Item> out;
  if (legend.axes) out.push_back(axesItem(st));
  if (legend.scaleBarPixelsPerMetre > 0) out.push_back(scaleBarItem(legend.scaleBarPixelsPerMetre, width, st));
  for (const ColourBar& b : legend.bars) out.push_back(colourBarItem(b, width, st));
  for (const Swatch& s : legend.swatches) out.push_back(swatchItem(s, st));
  return out;
}

// Places items in rows starting at `top`; returns the rows' total height (bottom margin included).
int flow(const std::vector<Item>& its, int width, const Style& st, int top, std::vector<std::pair<int, int>>* at) {
  const int gap = px(st.fontPx * 2.0), rowGap = px(st.fontPx * 0.9);
  int x = st.margin, y = top, rowH = 0;
  for (const Item& it : its) {
    if (x > st.margin && x + it.w > width - st.margin) {
      y += rowH + rowGap;
      x = st.margin;
      rowH = 0;
    }
    if (at) at->emplace_back(x, y);
    x += it.w + gap;
    rowH = std::max(rowH, it.h);
  }
  return its.empty() ? 0 : y + rowH + st.margin - top;
}

}  // namespace

Style styleForWidth(int width, Rgb background) {
  Style s;
  s.fontPx = std::clamp(width * 0.0105, 10.0, 30.0);
  s.margin = std::max(10, px(s.fontPx * 1.3));
  s.background = background;
  return s;
}

std::string formatNumber(double value, double step) {
  int decimals = 0;
  if (step > 0 && step < 1) decimals = std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(step - 2.5 * std::pow(10.0, std::floor(std::log10(step)))) < 1e-9 * step && step < 10) {
    decimals += 1;  // 2.5, 0.25: one more decimal than the power of ten suggests
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s(buf);
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0"
  return s;
}

void drawRoute(Image& image, const std::vector<Eigen::Vector2d>& points, Rgb colour, double widthPx) {
  drawPolyline(image, points, kInk, widthPx + 2.5, 0.85);
  drawPolyline(image, points, colour, widthPx, 1.0);
}

void drawMarker(Image& image, const Eigen::Vector2d& at, double radiusPx, Rgb colour, const std::string& label,
                const Style& st) {
  drawDisc(image, at, radiusPx + 1.5, Rgb{255, 255, 255}, kInk, 1.5);
  drawDisc(image, at, radiusPx, colour, colour, 0.0);
  if (label.empty()) return;
  const TextBox tb = measureText(label, st.fontPx);
  drawText(image, label, px(at.x() + radiusPx * 1.8), px(at.y() + tb.ascent / 2.0), st.fontPx, kInk, false, true);
}

std::string formatShort(double value) {
  std::string s = formatNumber(value, 0.01);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

int titleHeight(const std::string& title, const Style& st) {
  if (title.empty()) return st.margin;
  const TextBox tb = measureText(title, st.fontPx * 1.35, true);
  return st.margin + tb.ascent + tb.descent + px(st.fontPx * 0.8);
}

void drawTitle(Image& image, const std::string& title, const Style& st) {
  if (title.empty()) return;
  const TextBox tb = measureText(title, st.fontPx * 1.35, true);
  drawText(image, title, st.margin, st.margin + tb.ascent, st.fontPx * 1.35, st.text, true);
}

int legendHeight(const Legend& legend, int width, const Style& st) {
  return flow(items(legend, width, st), width, st, 0, nullptr);
}

void drawLegend(Image& image, const Legend& legend, int top, const Style& st) {
  const std::vector<Item> its = items(legend, image.width, st);
  std::vector<std::pair<int, int>> at;
  flow(its, image.width, st, top, &at);
  for (std::size_t k = 0; k < its.size(); ++k) its[k].draw(image, at[k].first, at[k].second);
}

}  // namespace voxnav::detail
