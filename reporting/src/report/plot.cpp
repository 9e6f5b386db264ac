#include "debrisflow/reporting/plot.hpp"

#include "debrisflow/core/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <cairo/cairo.h>

namespace debrisflow {

namespace {

struct SurfaceCloser {
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextCloser {
    void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceCloser>;
using ContextPtr = std::unique_ptr<cairo_t, ContextCloser>;

// The PNG encoded to memory, then put on disk by the one atomic writer.
void write_png(cairo_surface_t* s, const std::string& path) {
    std::string bytes;
    const auto append = [](void* out, const unsigned char* data, unsigned int n) {
        static_cast<std::string*>(out)->append(reinterpret_cast<const char*>(data), n);
        return CAIRO_STATUS_SUCCESS;
    };
    if (cairo_surface_write_to_png_stream(s, append, &bytes) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(path + ": cannot encode the PNG");
    write_file_atomic(path, bytes);
}

void colour(cairo_t* c, const Rgb& k, double alpha = 1.0) { cairo_set_source_rgba(c, k.r, k.g, k.b, alpha); }

void text(cairo_t* c, double x, double y, const std::string& s, double size, double align = 0.0, bool bold = false,
          double angle = 0.0) {
    cairo_select_font_face(c, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, size);
    cairo_text_extents_t e;
    cairo_text_extents(c, s.c_str(), &e);
    cairo_save(c);
    cairo_translate(c, x, y);
    cairo_rotate(c, angle);
    cairo_move_to(c, -align * e.x_advance, 0.0);
    cairo_show_text(c, s.c_str());
    cairo_restore(c);
}

std::string label(double v) {
    std::ostringstream s;
    const double a = std::abs(v);
    if (a != 0 && (a >= 1e5 || a < 1e-3)) s << std::scientific << std::setprecision(2) << v;
    else s << std::defaultfloat << std::setprecision(6) << v;
    return s.str();
}

// A legend label in lines of at most `chars` characters, broken at spaces (a longer word: its own line).
std::vector<std::string> wrap(const std::string& t, std::size_t chars) {
    std::vector<std::string> lines;
    std::istringstream words(t);
    std::string line;
    for (std::string w; words >> w;) {
        if (!line.empty() && line.size() + 1 + w.size() > chars) {
            lines.push_back(line);
            line.clear();
        }
        line += (line.empty() ? "" : " ") + w;
    }
    if (!line.empty() || lines.empty()) lines.push_back(line);
    return lines;
}

constexpr std::size_t kLegendChars = 30;  // of 12 px text in the 230 px legend column

}  // namespace

Rgb ColourRamp::at(double t) const {
    if (stops.empty()) return {0, 0, 0};
    if (!(t > 0)) return stops.front();
    if (t >= 1) return stops.back();
    const double u = t * static_cast<double>(stops.size() - 1);
    const std::size_t k = static_cast<std::size_t>(u);
    const double f = u - static_cast<double>(k);
    const Rgb a = stops[k], b = stops[std::min(k + 1, stops.size() - 1)];
    return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

ColourRamp colour_ramp(const std::string& name) {
    if (name == "depth")
        return {{{0.78, 0.91, 0.98}, {0.42, 0.68, 0.89}, {0.13, 0.44, 0.71}, {0.03, 0.19, 0.42}, {0.25, 0.0, 0.35}}};
    if (name == "velocity" || name == "pressure")
        return {{{0.99, 0.91, 0.64}, {0.99, 0.68, 0.38}, {0.94, 0.40, 0.20}, {0.74, 0.11, 0.15}, {0.40, 0.0, 0.05}}};
    // the class colours of the intensity GeoTIFF (run_files.cpp, after the Swiss hazard maps)
    if (name == "classes") return {{{1.0, 0.90, 0.0}, {0.0, 0.35, 1.0}, {0.90, 0.0, 0.0}}};
    if (name == "difference")  // less (blue) - none (white) - more (red)
        return {{{0.13, 0.40, 0.67}, {0.57, 0.77, 0.87}, {0.97, 0.97, 0.97}, {0.96, 0.65, 0.51}, {0.70, 0.09, 0.17}}};
    // viridis-like
    return {{{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}}};
}

Rgb palette(std::size_t k) {
    static const Rgb p[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17}, {1.0, 0.50, 0.05},
                            {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5},
                            {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
    return p[k % (sizeof(p) / sizeof(p[0]))];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
    std::vector<double> t;
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
    const double raw = (hi - lo) / std::max(target, 1);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    return t;
}

void render_chart(const std::string& png, const Chart& ch, int width, int height) {
    SurfacePtr surf(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
    ContextPtr c(cairo_create(surf.get()));
    cairo_t* cr = c.get();
    colour(cr, {1, 1, 1});
    cairo_paint(cr);
    const double left = 100, right = 190, top = 40, bottom = 55;
    const double pw = width - left - right, ph = height - top - bottom;
    double x0 = 1e300, x1 = -1e300, y0 = 0, y1 = -1e300;
    for (const auto& cv : ch.curves)
        for (std::size_t k = 0; k < cv.x.size() && k < cv.y.size(); ++k) {
            if (!std::isfinite(cv.x[k]) || !std::isfinite(cv.y[k])) continue;
            x0 = std::min(x0, cv.x[k]);
            x1 = std::max(x1, cv.x[k]);
            y0 = std::min(y0, cv.y[k]);
            y1 = std::max(y1, cv.y[k]);
        }
    if (!(x1 > x0)) x0 = 0, x1 = 1;
    if (!(y1 > y0)) y1 = y0 + 1;
    const double pad = 0.05 * (y1 - y0);
    y1 += pad;
    if (y0 < 0) y0 -= pad;
    auto X = [&](double v) { return left + (v - x0) / (x1 - x0) * pw; };
    auto Y = [&](double v) { return top + ph - (v - y0) / (y1 - y0) * ph; };
    // grid and ticks
    cairo_set_line_width(cr, 1.0);
    for (double t : nice_ticks(x0, x1, 8)) {
        colour(cr, {0.88, 0.88, 0.88});
        cairo_move_to(cr, X(t), top);
        cairo_line_to(cr, X(t), top + ph);
        cairo_stroke(cr);
        colour(cr, {0.2, 0.2, 0.2});
        text(cr, X(t), top + ph + 17, label(t), 12, 0.5);
    }
    for (double t : nice_ticks(y0, y1, 6)) {
        colour(cr, {0.88, 0.88, 0.88});
        cairo_move_to(cr, left, Y(t));
        cairo_line_to(cr, left + pw, Y(t));
        cairo_stroke(cr);
        colour(cr, {0.2, 0.2, 0.2});
        text(cr, left - 6, Y(t) + 4, label(t), 12, 1.0);
    }
    colour(cr, {0.2, 0.2, 0.2});
    cairo_rectangle(cr, left, top, pw, ph);
    cairo_stroke(cr);
    text(cr, left + pw / 2, top + ph + 40, ch.x_label, 13, 0.5);
    text(cr, 18, top + ph / 2, ch.y_label, 13, 0.5, false, -M_PI / 2);
    text(cr, left, 25, ch.title, 15, 0.0, true);
    // curves
    cairo_save(cr);
    cairo_rectangle(cr, left, top, pw, ph);
    cairo_clip(cr);
    for (std::size_t k = 0; k < ch.curves.size(); ++k) {
        const Curve& cv = ch.curves[k];
        colour(cr, palette(k));
        cairo_set_line_width(cr, 2.0);
        const double dash[] = {7.0, 4.0};
        cairo_set_dash(cr, dash, cv.dashed ? 2 : 0, 0);
        bool pen = false;
        for (std::size_t i = 0; i < cv.x.size() && i < cv.y.size(); ++i) {
            if (!std::isfinite(cv.x[i]) || !std::isfinite(cv.y[i])) {
                pen = false;
                continue;
            }
            if (pen) cairo_line_to(cr, X(cv.x[i]), Y(cv.y[i]));
            else cairo_move_to(cr, X(cv.x[i]), Y(cv.y[i]));
            pen = true;
        }
        cairo_stroke(cr);
        cairo_set_dash(cr, dash, 0, 0);
    }
    cairo_restore(cr);
    // legend
    for (std::size_t k = 0; k < ch.curves.size(); ++k) {
        const double ly = top + 12 + 20.0 * static_cast<double>(k);
        colour(cr, palette(k));
        cairo_set_line_width(cr, 3.0);
        cairo_move_to(cr, left + pw + 15, ly - 4);
        cairo_line_to(cr, left + pw + 40, ly - 4);
        cairo_stroke(cr);
        colour(cr, {0.1, 0.1, 0.1});
        text(cr, left + pw + 46, ly, ch.curves[k].label, 12);
    }
    write_png(surf.get(), png);
}

Raster hillshade(const Raster& dem) {
    Raster h = dem.like();
    const double az = 315.0 * M_PI / 180.0, alt = 45.0 * M_PI / 180.0;
    for (int r = 0; r < dem.ny; ++r)
        for (int c = 0; c < dem.nx; ++c) {
            auto z = [&](int cc, int rr) {
                cc = std::clamp(cc, 0, dem.nx - 1);
                rr = std::clamp(rr, 0, dem.ny - 1);
                const double v = dem.at(cc, rr);
                return std::isfinite(v) ? v : dem.at(c, r);
            };
            if (!std::isfinite(dem.at(c, r))) continue;
            const double dzdx = (z(c + 1, r) - z(c - 1, r)) / (2 * dem.dx);
            const double dzdy = (z(c, r - 1) - z(c, r + 1)) / (2 * dem.dy);  // north is row - 1
            const double slope = std::atan(std::hypot(dzdx, dzdy));
            const double aspect = std::atan2(-dzdx, -dzdy);  // direction the slope faces (from north, clockwise)
            const double v = std::cos(alt) * std::sin(slope) * std::cos(az - aspect) + std::sin(alt) * std::cos(slope);
            h.at(c, r) = std::clamp(v, 0.0, 1.0);
        }
    return h;
}

void render_map(const std::string& png, const MapPicture& m, int width) {
    const auto [ex0, ey0, ex1, ey1] = m.extent;
    const double legend_w = 230, title_h = 40, margin = 12;
    const double mw = width - legend_w - 2 * margin;
    const double scale = mw / (ex1 - ex0);  // pixels per metre
    const double mh = (ey1 - ey0) * scale;
    // the legend's labels in lines, once: they size the picture and are drawn
    std::vector<std::vector<std::string>> class_lines, overlay_lines;
    for (const auto& c : m.classes) class_lines.push_back(wrap(c, kLegendChars));
    for (const MapOverlay& o : m.overlays) overlay_lines.push_back(o.legend.empty() ? std::vector<std::string>{} : wrap(o.legend, kLegendChars));
    // tall enough for the whole legend: the unit, the colour bar or classes, every overlay
    double legend_h = 16 + (m.classes.empty() && m.values ? std::min(220.0, mh - 40.0) + 20 : 10.0);
    for (const auto& lines : class_lines) legend_h += 22 + 15.0 * (lines.size() - 1);
    for (const auto& lines : overlay_lines)
        if (!lines.empty()) legend_h += 20 + 15.0 * (lines.size() - 1);
    const int height = static_cast<int>(std::max({mh + title_h + 2 * margin + 40, legend_h + title_h + 2 * margin + 20, 300.0}));
    SurfacePtr surf(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
    ContextPtr c(cairo_create(surf.get()));
    cairo_t* cr = c.get();
    colour(cr, {1, 1, 1});
    cairo_paint(cr);
    colour(cr, {0.1, 0.1, 0.1});
    text(cr, margin, 26, m.title, 16, 0.0, true);
    const double ox = margin, oy = title_h + margin;
    // raster: one pixel at a time into an image surface
    const int iw = static_cast<int>(mw), ih = static_cast<int>(mh);
    SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_RGB24, iw, ih));
    cairo_surface_flush(img.get());
    unsigned char* data = cairo_image_surface_get_data(img.get());
    const int stride = cairo_image_surface_get_stride(img.get());
    for (int py = 0; py < ih; ++py)
        for (int px = 0; px < iw; ++px) {
            const double x = ex0 + (px + 0.5) / scale, y = ey1 - (py + 0.5) / scale;
            double shade = 1.0;
            int cc, rr;
            bool on_relief = false;
            if (m.relief && m.relief->cell_of(x, y, cc, rr) && std::isfinite(m.relief->at(cc, rr))) {
                shade = 0.35 + 0.65 * m.relief->at(cc, rr);
                on_relief = true;
            }
            Rgb k = on_relief ? Rgb{0.93 * shade, 0.92 * shade, 0.89 * shade} : Rgb{1, 1, 1};
            if (m.values && m.values->cell_of(x, y, cc, rr)) {
                const double v = m.values->at(cc, rr);
                if (std::isfinite(v) && (m.hide_by_magnitude ? std::abs(v) : v) > m.hide_below) {
                    const Rgb r = m.classes.empty()
                                      ? m.ramp.at((v - m.vmin) / (m.vmax - m.vmin))
                                      : m.ramp.at(m.classes.size() > 1 ? (v - 1.0) / (m.classes.size() - 1.0) : 0.0);
                    const double a = 0.85;
                    k = {a * r.r * (0.75 + 0.25 * shade) + (1 - a) * k.r, a * r.g * (0.75 + 0.25 * shade) + (1 - a) * k.g,
                         a * r.b * (0.75 + 0.25 * shade) + (1 - a) * k.b};
                }
            }
            unsigned char* p = data + py * stride + 4 * px;
            p[0] = static_cast<unsigned char>(255 * std::clamp(k.b, 0.0, 1.0));
            p[1] = static_cast<unsigned char>(255 * std::clamp(k.g, 0.0, 1.0));
            p[2] = static_cast<unsigned char>(255 * std::clamp(k.r, 0.0, 1.0));
        }
    cairo_surface_mark_dirty(img.get());
    cairo_set_source_surface(cr, img.get(), ox, oy);
    cairo_paint(cr);
    auto X = [&](double x) { return ox + (x - ex0) * scale; };
    auto Y = [&](double y) { return oy + (ey1 - y) * scale; };
    // overlays
    cairo_save(cr);
    cairo_rectangle(cr, ox, oy, iw, ih);
    cairo_clip(cr);
    for (const MapOverlay& o : m.overlays) {
        const double dash[] = {6.0, 4.0};
        cairo_set_dash(cr, dash, o.dashed ? 2 : 0, 0);
        cairo_set_line_width(cr, o.width);
        for (const Polygon& p : o.polygons) {
            auto ring = [&](const Ring& r) {
                for (std::size_t k = 0; k < r.size(); ++k)
                    (k ? cairo_line_to : cairo_move_to)(cr, X(r[k].x), Y(r[k].y));
                cairo_close_path(cr);
            };
            ring(p.outer);
            for (const Ring& h : p.holes) ring(h);
            if (o.fill) {
                colour(cr, o.colour, 0.18);
                cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
                cairo_fill_preserve(cr);
            }
            colour(cr, o.colour);
            cairo_stroke(cr);
        }
        for (const Polyline& l : o.lines) {
            for (std::size_t k = 0; k < l.size(); ++k) (k ? cairo_line_to : cairo_move_to)(cr, X(l[k].x), Y(l[k].y));
            colour(cr, o.colour);
            cairo_stroke(cr);
        }
        cairo_set_dash(cr, dash, 0, 0);
        for (const auto& [p, s] : o.labels) {
            colour(cr, {1, 1, 1}, 0.8);
            text(cr, X(p.x) + 1, Y(p.y) + 1, s, 12, 0.5, true);
            colour(cr, o.colour);
            text(cr, X(p.x), Y(p.y), s, 12, 0.5, true);
        }
    }
    cairo_restore(cr);
    colour(cr, {0.3, 0.3, 0.3});
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, ox, oy, iw, ih);
    cairo_stroke(cr);
    // scale bar and north arrow
    const double target = (ex1 - ex0) / 5;  // the largest 1, 2 or 5 x 10^k below a fifth of the width
    const double mag = std::pow(10.0, std::floor(std::log10(target)));
    const double bar = target >= 5 * mag ? 5 * mag : (target >= 2 * mag ? 2 * mag : mag);
    const double bx = ox + 10, by = oy + ih - 14;
    colour(cr, {1, 1, 1}, 0.85);
    cairo_rectangle(cr, bx - 5, by - 20, bar * scale + 50, 28);
    cairo_fill(cr);
    colour(cr, {0, 0, 0});
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, bx, by);
    cairo_line_to(cr, bx + bar * scale, by);
    cairo_stroke(cr);
    text(cr, bx + bar * scale + 6, by + 4, label(bar) + " m", 12);
    const double nx = ox + iw - 22, ny = oy + 12;
    cairo_move_to(cr, nx, ny);
    cairo_line_to(cr, nx - 7, ny + 20);
    cairo_line_to(cr, nx + 7, ny + 20);
    cairo_close_path(cr);
    cairo_fill(cr);
    text(cr, nx, ny + 34, "N", 12, 0.5, true);
    // legend
    const double lx = ox + iw + 18;
    double ly = oy + 10;
    colour(cr, {0.1, 0.1, 0.1});
    text(cr, lx, ly + 4, m.unit, 13, 0.0, true);
    ly += 16;
    if (m.classes.empty() && m.values) {
        const double bh = std::min(220.0, ih - 40.0);
        for (int k = 0; k < static_cast<int>(bh); ++k) {
            colour(cr, m.ramp.at(1.0 - k / bh));
            cairo_rectangle(cr, lx, ly + k, 22, 1.2);
            cairo_fill(cr);
        }
        colour(cr, {0.1, 0.1, 0.1});
        // the ends marked: the top is ">=" when values above it are drawn in its colour
        double above = -1e300;
        for (double v : m.values->z)
            if (std::isfinite(v)) above = std::max(above, v);
        const bool clipped = above > m.vmax * (1 + 1e-9) + 1e-12;
        std::vector<double> ticks;
        for (double t : nice_ticks(m.vmin, m.vmax, 5))
            if (std::abs(t - m.vmax) > 0.08 * (m.vmax - m.vmin) && std::abs(t - m.vmin) > 0.08 * (m.vmax - m.vmin)) ticks.push_back(t);
        ticks.push_back(m.vmin);
        ticks.push_back(m.vmax);
        for (double t : ticks) {
            const double yy = ly + bh * (1.0 - (t - m.vmin) / (m.vmax - m.vmin));
            cairo_move_to(cr, lx + 22, yy);
            cairo_line_to(cr, lx + 27, yy);
            cairo_stroke(cr);
            const bool end = t == m.vmax || t == m.vmin;
            std::ostringstream v;
            v << std::setprecision(3) << t;  // the ends: 3 significant digits
            text(cr, lx + 31, yy + 4, (t == m.vmax && clipped ? ">= " : "") + (end ? v.str() : label(t)), 12, 0.0, end);
        }
        ly += bh + 20;
    } else {
        for (std::size_t k = 0; k < m.classes.size(); ++k) {
            colour(cr, m.ramp.at(m.classes.size() > 1 ? static_cast<double>(k) / (m.classes.size() - 1.0) : 0.0));
            cairo_rectangle(cr, lx, ly, 22, 16);
            cairo_fill(cr);
            colour(cr, {0.1, 0.1, 0.1});
            const auto& lines = class_lines[k];
            for (std::size_t l = 0; l < lines.size(); ++l) text(cr, lx + 30, ly + 13 + 15.0 * l, lines[l], 12);
            ly += 22 + 15.0 * (lines.size() - 1);
        }
        ly += 10;
    }
    for (std::size_t k = 0; k < m.overlays.size(); ++k) {
        const MapOverlay& o = m.overlays[k];
        const auto& lines = overlay_lines[k];
        if (lines.empty()) continue;
        colour(cr, o.colour);
        cairo_set_line_width(cr, 2.5);
        const double dash[] = {6.0, 4.0};
        cairo_set_dash(cr, dash, o.dashed ? 2 : 0, 0);
        cairo_move_to(cr, lx, ly);
        cairo_line_to(cr, lx + 22, ly);
        cairo_stroke(cr);
        cairo_set_dash(cr, dash, 0, 0);
        colour(cr, {0.1, 0.1, 0.1});
        for (std::size_t l = 0; l < lines.size(); ++l) text(cr, lx + 30, ly + 4 + 15.0 * l, lines[l], 12);
        ly += 20 + 15.0 * (lines.size() - 1);
    }
    write_png(surf.get(), png);
}

}  // namespace debrisflow
