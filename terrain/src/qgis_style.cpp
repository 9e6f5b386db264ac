#include "debrisflow/terrain/qgis_style.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace debrisflow {

namespace {

std::string hex(const Rgb8& c) {
    char s[8];
    std::snprintf(s, sizeof s, "#%02x%02x%02x", c[0], c[1], c[2]);
    return s;
}

std::string xml_escape(const std::string& t) {
    std::string o;
    for (char ch : t) {
        if (ch == '&') o += "&amp;";
        else if (ch == '<') o += "&lt;";
        else if (ch == '>') o += "&gt;";
        else if (ch == '"') o += "&quot;";
        else o += ch;
    }
    return o;
}

const char* kHeader = "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n<qgis version=\"3.28.0\" styleCategories=\"Symbology\">\n";

}  // namespace

std::string qml_path(const std::string& layer_path) {
    return std::filesystem::path(layer_path).replace_extension(".qml").string();
}

std::string raster_qml(const Raster& raster, const MapStyle& style, const std::vector<std::string>& class_labels) {
    std::ostringstream q;
    q.precision(6);
    q << kHeader << " <pipe>\n";
    if (!style.classes.empty()) {
        q << "  <rasterrenderer type=\"paletted\" band=\"1\" opacity=\"1\" alphaBand=\"-1\" nodataColor=\"\">\n"
          << "   <colorPalette>\n";
        for (std::size_t k = 0; k < style.classes.size(); ++k)
            q << "    <paletteEntry value=\"" << k + 1 << "\" color=\"" << hex(style.classes[k]) << "\" alpha=\"255\" label=\""
              << xml_escape(k < class_labels.size() ? class_labels[k] : std::to_string(k + 1)) << "\"/>\n";
        q << "   </colorPalette>\n  </rasterrenderer>\n";
    } else {
        double lo = 1e300, hi = -1e300;
        for (double v : raster.z)
            if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
        if (!(hi >= lo)) lo = 0, hi = 1;
        if (hi == lo) hi = lo + 1;
        // yellow to dark red (ColorBrewer YlOrRd), the last stop marked as the largest value
        static const Rgb8 ramp[5] = {{{255, 255, 178}}, {{254, 204, 92}}, {{253, 141, 60}}, {{240, 59, 32}}, {{189, 0, 38}}};
        q << "  <rasterrenderer type=\"singlebandpseudocolor\" band=\"1\" opacity=\"1\" alphaBand=\"-1\" classificationMin=\""
          << lo << "\" classificationMax=\"" << hi << "\" nodataColor=\"\">\n"
          << "   <rastershader>\n    <colorrampshader colorRampType=\"INTERPOLATED\" classificationMode=\"1\" clip=\"0\" "
             "minimumValue=\"" << lo << "\" maximumValue=\"" << hi << "\">\n";
        for (int k = 0; k < 5; ++k) {
            const double v = lo + (hi - lo) * k / 4.0;
            std::ostringstream label;
            label.precision(3);
            label << (k == 0 ? "<= " : k == 4 ? ">= " : "") << v << (style.unit.empty() ? "" : " " + style.unit);
            q << "     <item value=\"" << v << "\" color=\"" << hex(ramp[k]) << "\" alpha=\"255\" label=\""
              << xml_escape(label.str()) << "\"/>\n";
        }
        q << "    </colorrampshader>\n   </rastershader>\n  </rasterrenderer>\n";
    }
    q << " </pipe>\n</qgis>\n";
    return q.str();
}

std::string polygon_qml(const Rgb8& fill, double opacity) {
    const Rgb8 edge{fill[0] * 2 / 3, fill[1] * 2 / 3, fill[2] * 2 / 3};
    std::ostringstream q;
    q << kHeader << " <renderer-v2 type=\"singleSymbol\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\">\n"
      << "  <symbols>\n   <symbol type=\"fill\" name=\"0\" alpha=\"" << opacity << "\" clip_to_extent=\"1\" force_rhr=\"0\">\n"
      << "    <layer class=\"SimpleFill\" enabled=\"1\" locked=\"0\" pass=\"0\">\n     <Option type=\"Map\">\n"
      << "      <Option name=\"color\" type=\"QString\" value=\"" << fill[0] << "," << fill[1] << "," << fill[2] << ",255\"/>\n"
      << "      <Option name=\"outline_color\" type=\"QString\" value=\"" << edge[0] << "," << edge[1] << "," << edge[2] << ",255\"/>\n"
      << "      <Option name=\"outline_style\" type=\"QString\" value=\"solid\"/>\n"
      << "      <Option name=\"outline_width\" type=\"QString\" value=\"0.4\"/>\n"
      << "      <Option name=\"style\" type=\"QString\" value=\"solid\"/>\n"
      << "     </Option>\n    </layer>\n   </symbol>\n  </symbols>\n </renderer-v2>\n</qgis>\n";
    return q.str();
}

std::string line_qml(const Rgb8& colour, double width_mm) {
    std::ostringstream q;
    q << kHeader << " <renderer-v2 type=\"singleSymbol\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\">\n"
      << "  <symbols>\n   <symbol type=\"line\" name=\"0\" alpha=\"1\" clip_to_extent=\"1\" force_rhr=\"0\">\n"
      << "    <layer class=\"SimpleLine\" enabled=\"1\" locked=\"0\" pass=\"0\">\n     <Option type=\"Map\">\n"
      << "      <Option name=\"line_color\" type=\"QString\" value=\"" << colour[0] << "," << colour[1] << "," << colour[2] << ",255\"/>\n"
      << "      <Option name=\"line_style\" type=\"QString\" value=\"solid\"/>\n"
      << "      <Option name=\"line_width\" type=\"QString\" value=\"" << width_mm << "\"/>\n"
      << "     </Option>\n    </layer>\n   </symbol>\n  </symbols>\n </renderer-v2>\n</qgis>\n";
    return q.str();
}

}  // namespace debrisflow
