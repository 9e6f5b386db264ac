#include "debrisflow/terrain/vector_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include "debrisflow/terrain/raster.hpp"
#include "gdal_init.hpp"
#include "vsimem_file.hpp"
#include "debrisflow/terrain/raster_io.hpp"

namespace debrisflow {

namespace {

struct DatasetCloser {
    void operator()(GDALDataset* d) const { GDALClose(d); }
};

Ring ring_of(const OGRLinearRing* r) {
    Ring out;
    if (!r) return out;
    for (int i = 0; i < r->getNumPoints(); ++i) out.push_back({r->getX(i), r->getY(i)});
    if (out.size() > 1 && out.front().x == out.back().x && out.front().y == out.back().y) out.pop_back();
    return out;
}

void collect(const OGRGeometry* g, Feature& f) {
    if (!g) return;
    switch (wkbFlatten(g->getGeometryType())) {
        case wkbPolygon: {
            const auto* p = g->toPolygon();
            Polygon poly;
            poly.outer = ring_of(p->getExteriorRing());
            for (int k = 0; k < p->getNumInteriorRings(); ++k) poly.holes.push_back(ring_of(p->getInteriorRing(k)));
            f.polygons.push_back(poly);
            break;
        }
        case wkbLineString: {
            const auto* l = g->toLineString();
            Polyline line;
            for (int i = 0; i < l->getNumPoints(); ++i) line.push_back({l->getX(i), l->getY(i)});
            f.lines.push_back(line);
            break;
        }
        case wkbPoint: f.points.push_back({g->toPoint()->getX(), g->toPoint()->getY()}); break;
        case wkbMultiPolygon:
        case wkbMultiLineString:
        case wkbMultiPoint:
        case wkbGeometryCollection: {
            const auto* c = g->toGeometryCollection();
            for (int k = 0; k < c->getNumGeometries(); ++k) collect(c->getGeometryRef(k), f);
            break;
        }
        default: break;
    }
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

// The regions of a label grid (same geometry as `grid`; 0: none) as polygons in a memory layer,
// one feature per region with its label in field 0 (GDALPolygonize).
struct Polygonized {
    std::unique_ptr<GDALDataset, DatasetCloser> raster, vectors;
    OGRLayer* layer = nullptr;
    Polygonized(const Raster& grid, std::vector<std::int32_t>& label, const std::string& what) {
        ensure_gdal();
        GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
        GDALDriver* mem_vec = GetGDALDriverManager()->GetDriverByName("Memory");
        if (!mem || !mem_vec) throw TerrainError("GDAL has no MEM or Memory driver");
        raster.reset(mem->Create("", grid.nx, grid.ny, 1, GDT_Int32, nullptr));
        if (!raster) throw TerrainError(what + ": cannot prepare the regions" + last_gdal_error());
        double gt[6] = {grid.x0, grid.dx, 0.0, grid.y0, 0.0, -grid.dy};
        raster->SetGeoTransform(gt);
        GDALRasterBand* band = raster->GetRasterBand(1);
        if (band->RasterIO(GF_Write, 0, 0, grid.nx, grid.ny, label.data(), grid.nx, grid.ny, GDT_Int32, 0, 0) != CE_None)
            throw TerrainError(what + ": cannot prepare the regions");
        vectors.reset(mem_vec->Create("", 0, 0, 0, GDT_Unknown, nullptr));
        if (vectors) layer = vectors->CreateLayer("regions", nullptr, wkbPolygon, nullptr);
        if (!layer) throw TerrainError(what + ": cannot prepare the region layer" + last_gdal_error());
        OGRFieldDefn id_field("region", OFTInteger);
        layer->CreateField(&id_field);
        if (GDALPolygonize(band, band, layer, 0, nullptr, nullptr, nullptr) != CE_None)
            throw TerrainError(what + ": cannot polygonise the regions");
    }
};

}  // namespace

std::string Feature::attribute(const std::string& name) const {
    for (const auto& [k, v] : attributes)
        if (lower(k) == lower(name)) return v;
    return "";
}

std::vector<Feature> read_features(const std::string& path, const std::string& target_wkt, const std::string& layer) {
    ensure_gdal();
    if (!std::filesystem::exists(path)) throw TerrainError(path + ": vector file not found");
    std::unique_ptr<GDALDataset, DatasetCloser> ds(
        static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (!ds) throw TerrainError(path + ": not a vector layer GDAL/OGR can read");
    OGRLayer* lyr = layer.empty() ? (ds->GetLayerCount() > 0 ? ds->GetLayer(0) : nullptr) : ds->GetLayerByName(layer.c_str());
    if (!lyr) throw TerrainError(path + ": no layer" + (layer.empty() ? std::string() : " named '" + layer + "'"));

    std::unique_ptr<OGRCoordinateTransformation> ct;
    const OGRSpatialReference* lsrs = lyr->GetSpatialRef();
    std::string lsrs_label;  // the layer's CRS as WKT, for the messages
    if (lsrs && !target_wkt.empty()) {
        char* w = nullptr;
        lsrs->exportToWkt(&w);
        const std::string lwkt = w ? w : "";
        CPLFree(w);
        lsrs_label = lwkt;
        if (!same_crs(lwkt, target_wkt)) {
            OGRSpatialReference from(*lsrs), to;
            to.importFromWkt(target_wkt.c_str());
            from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
            to.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
            ct.reset(OGRCreateCoordinateTransformation(&from, &to));
            if (!ct)
                throw TerrainError(path + ": cannot transform the layer's CRS " + crs_label(lwkt) + " to the working CRS " +
                                   crs_label(target_wkt));
        }
    }
    std::vector<Feature> out;
    lyr->ResetReading();
    while (OGRFeature* raw = lyr->GetNextFeature()) {
        std::unique_ptr<OGRFeature, void (*)(OGRFeature*)> feat(raw, OGRFeature::DestroyFeature);
        Feature f;
        for (int k = 0; k < feat->GetFieldCount(); ++k)
            if (feat->IsFieldSetAndNotNull(k)) f.attributes[feat->GetFieldDefnRef(k)->GetNameRef()] = feat->GetFieldAsString(k);
        OGRGeometry* g = feat->GetGeometryRef();
        if (g && ct && g->transform(ct.get()) != OGRERR_NONE) {
            // a GeoJSON that names no CRS is read as WGS 84: that is the likely mistake; one that
            // names it has coordinates of another CRS than it says
            std::ifstream in(path);
            const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            const std::string ext = std::filesystem::path(path).extension().string();
            const bool unnamed = (ext == ".geojson" || ext == ".json") && text.find("\"crs\"") == std::string::npos;
            throw TerrainError(path + ": a feature could not be transformed from the layer's CRS " + crs_label(lsrs_label) + " to " +
                               crs_label(target_wkt) + " (its coordinates lie outside that CRS's area; " +
                               (unnamed ? "a GeoJSON without a \"crs\" member is read as WGS 84 longitude/latitude: give the "
                                          "layer its CRS, e.g. a \"crs\" member or a .prj)"
                                        : "the layer declares " + crs_label(lsrs_label) +
                                              ": are its coordinates in another CRS? fix its CRS declaration)"));
        }
        collect(g, f);
        out.push_back(std::move(f));
    }
    return out;
}

namespace {

// A new vector file (GeoJSON: one layer, or GeoPackage, by the extension) written in memory;
// commit() puts it on disk atomically.
class VectorOut {
public:
    VectorOut(const std::string& path, const std::string& wkt) : path_(path) {
        ensure_gdal();
        const std::string ext = lower(std::filesystem::path(path).extension().string());
        const char* driver = ext == ".gpkg" ? "GPKG" : "GeoJSON";
        GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(driver);
        if (!drv) throw TerrainError(std::string("GDAL has no ") + driver + " driver");
        mem_ = std::make_unique<VsiMemFile>(ext);
        ds_.reset(drv->Create(mem_->name().c_str(), 0, 0, 0, GDT_Unknown, nullptr));
        if (!ds_) throw TerrainError(path + ": cannot create the vector file" + last_gdal_error());
        if (!wkt.empty()) srs_.importFromWkt(wkt.c_str());
        srs_.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        has_srs_ = !wkt.empty();
    }
    OGRLayer* add_layer(const std::string& name, OGRwkbGeometryType type) {
        OGRLayer* l = ds_->CreateLayer(name.c_str(), has_srs_ ? &srs_ : nullptr, type, nullptr);
        if (!l) throw TerrainError(path_ + ": cannot create the layer " + name + last_gdal_error());
        return l;
    }
    const std::string& path() const { return path_; }
    /// Runs SQL on the file (a GeoPackage: SQLite); throws on an error.
    void sql(const std::string& statement) {
        CPLErrorReset();
        OGRLayer* result = ds_->ExecuteSQL(statement.c_str(), nullptr, nullptr);
        if (result) ds_->ReleaseResultSet(result);
        if (CPLGetLastErrorType() >= CE_Failure) throw TerrainError(path_ + ": " + statement.substr(0, 40) + "...: " + last_gdal_error());
    }
    void commit() {
        CPLErrorReset();
        GDALClose(ds_.release());  // the driver's last writes, in memory (GDAL 3.6's close returns nothing)
        if (CPLGetLastErrorType() >= CE_Failure) throw TerrainError(path_ + ": cannot finish the vector file" + last_gdal_error());
        mem_->save(path_);
    }

private:
    std::string path_;
    std::unique_ptr<VsiMemFile> mem_;  // outlives ds_ (declared first, destroyed last)
    std::unique_ptr<GDALDataset, DatasetCloser> ds_;
    OGRSpatialReference srs_;
    bool has_srs_ = false;
};

OGRPolygon ogr_polygon(const Polygon& poly) {
    OGRPolygon g;
    auto add_ring = [&](const Ring& r) {
        OGRLinearRing lr;
        for (const Point2& p : r) lr.addPoint(p.x, p.y);
        if (!r.empty()) lr.addPoint(r.front().x, r.front().y);
        g.addRing(&lr);
    };
    add_ring(poly.outer);
    for (const Ring& h : poly.holes) add_ring(h);
    return g;
}

}  // namespace

void write_vector_layers(const std::string& path, const std::string& wkt, const std::vector<VectorLayer>& layers) {
    VectorOut out(path, wkt);
    for (const VectorLayer& layer : layers) {
        bool multi = false;
        for (const VectorFeature& f : layer.features) multi = multi || f.polygons.size() > 1;
        OGRLayer* lyr = out.add_layer(layer.name, layer.lines ? wkbLineString : multi ? wkbMultiPolygon : wkbPolygon);
        if (!layer.features.empty()) {  // the fields, from the first feature
            for (const auto& [name, v] : layer.features.front().texts) {
                OGRFieldDefn d(name.c_str(), OFTString);
                lyr->CreateField(&d);
            }
            for (const auto& [name, v] : layer.features.front().numbers) {
                OGRFieldDefn d(name.c_str(), OFTReal);
                lyr->CreateField(&d);
            }
        }
        for (const VectorFeature& vf : layer.features) {
            OGRFeature* f = OGRFeature::CreateFeature(lyr->GetLayerDefn());
            for (const auto& [name, v] : vf.texts) f->SetField(name.c_str(), v.c_str());
            for (const auto& [name, v] : vf.numbers)
                if (v) f->SetField(name.c_str(), *v);
                else f->SetFieldNull(f->GetFieldIndex(name.c_str()));
            OGRLineString line;
            OGRMultiPolygon polys;
            OGRPolygon one;
            if (layer.lines) {
                for (const Point2& p : vf.line) line.addPoint(p.x, p.y);
                f->SetGeometry(&line);
            } else if (multi) {
                for (const Polygon& p : vf.polygons) {
                    const OGRPolygon g = ogr_polygon(p);
                    polys.addGeometry(&g);
                }
                f->SetGeometry(&polys);
            } else if (!vf.polygons.empty()) {
                one = ogr_polygon(vf.polygons.front());
                f->SetGeometry(&one);
            }
            const OGRErr err = lyr->CreateFeature(f);
            OGRFeature::DestroyFeature(f);
            if (err != OGRERR_NONE) throw TerrainError(path + ": cannot write a feature of layer " + layer.name + last_gdal_error());
        }
    }
    // the styles, where QGIS looks for a GeoPackage layer's default style
    const bool gpkg = lower(std::filesystem::path(path).extension().string()) == ".gpkg";
    bool styles = false;
    for (const VectorLayer& layer : layers) {
        if (!gpkg || layer.qml.empty()) continue;
        if (!styles) {
            out.sql("CREATE TABLE layer_styles (id INTEGER PRIMARY KEY AUTOINCREMENT, f_table_catalog TEXT(256), "
                    "f_table_schema TEXT(256), f_table_name TEXT(256), f_geometry_column TEXT(256), styleName TEXT(30), "
                    "styleQML TEXT, styleSLD TEXT, useAsDefault BOOLEAN, description TEXT, owner TEXT(30), ui TEXT(30), "
                    "update_time DATETIME DEFAULT CURRENT_TIMESTAMP)");
            out.sql("INSERT INTO gpkg_contents (table_name, data_type, identifier) VALUES ('layer_styles', 'attributes', 'layer_styles')");
            styles = true;
        }
        auto quoted = [](const std::string& t) {
            std::string q = "'";
            for (char ch : t) q += ch == '\'' ? std::string("''") : std::string(1, ch);
            return q + "'";
        };
        out.sql("INSERT INTO layer_styles (f_table_catalog, f_table_schema, f_table_name, f_geometry_column, styleName, "
                "styleQML, styleSLD, useAsDefault, description, owner, ui) VALUES ('', '', " + quoted(layer.name) +
                ", 'geom', " + quoted(layer.name) + ", " + quoted(layer.qml) + ", '', 1, 'debrisflow', '', '')");
    }
    out.commit();
}

void write_polygons(const std::string& path, const std::vector<std::pair<std::string, Polygon>>& polygons,
                    const std::string& wkt, const std::string& layer_name) {
    VectorLayer layer{layer_name, false, {}};
    for (const auto& [name, poly] : polygons) layer.features.push_back({{poly}, {}, {{"name", name}}, {}});
    write_vector_layers(path, wkt, {layer});
}

std::pair<VectorLayer, std::size_t> region_layer(const Raster& mask, const Raster& value, double min_area_m2,
                                                 const std::string& layer_name) {
    // connected regions of the mask (4-neighbour, as GDALPolygonize joins cells), labelled 1..n
    const int nx = mask.nx, ny = mask.ny;
    std::vector<std::int32_t> label(mask.z.size(), 0);
    std::vector<double> area{0.0}, top{0.0};
    const double cell = mask.dx * mask.dy;
    std::vector<std::size_t> stack;
    for (std::size_t start = 0; start < label.size(); ++start) {
        if (label[start] || !(std::isfinite(mask.z[start]) && mask.z[start] > 0.5)) continue;
        const auto id = static_cast<std::int32_t>(area.size());
        area.push_back(0.0);
        top.push_back(0.0);
        label[start] = id;
        stack.assign(1, start);
        while (!stack.empty()) {
            const std::size_t k = stack.back();
            stack.pop_back();
            area[id] += cell;
            if (k < value.z.size() && std::isfinite(value.z[k])) top[id] = std::max(top[id], value.z[k]);
            const int c = static_cast<int>(k % nx), r = static_cast<int>(k / nx);
            const int nb[4][2] = {{c - 1, r}, {c + 1, r}, {c, r - 1}, {c, r + 1}};
            for (const auto& q : nb) {
                if (q[0] < 0 || q[0] >= nx || q[1] < 0 || q[1] >= ny) continue;
                const std::size_t n = static_cast<std::size_t>(q[1]) * nx + q[0];
                if (!label[n] && std::isfinite(mask.z[n]) && mask.z[n] > 0.5) {
                    label[n] = id;
                    stack.push_back(n);
                }
            }
        }
    }
    // the kept regions keep their labels; the others are cleared
    std::vector<std::int32_t> keep_id(area.size(), 0);
    std::size_t kept = 0;
    for (std::size_t id = 1; id < area.size(); ++id)
        if (area[id] >= min_area_m2) keep_id[id] = static_cast<std::int32_t>(id), ++kept;
    for (auto& l : label) l = keep_id[static_cast<std::size_t>(l)];

    // polygonise, then one feature per GDAL polygon with its region's attributes
    const Polygonized regions(mask, label, layer_name);
    VectorLayer layer{layer_name, false, {}};
    regions.layer->ResetReading();
    int n = 0;
    for (OGRFeature* in = regions.layer->GetNextFeature(); in; in = regions.layer->GetNextFeature()) {
        const auto id = static_cast<std::size_t>(in->GetFieldAsInteger(0));
        Feature g;
        collect(in->GetGeometryRef(), g);
        OGRFeature::DestroyFeature(in);
        layer.features.push_back(
            {g.polygons, {}, {}, {{"region", ++n}, {"value", 1.0}, {"area_m2", area[id]}, {"max_depth_m", top[id]}}});
    }
    return {layer, kept};
}

std::size_t write_region_polygons(const std::string& path, const Raster& mask, const Raster& value, double min_area_m2,
                                  const std::string& layer_name) {
    const auto [layer, kept] = region_layer(mask, value, min_area_m2, layer_name);
    write_vector_layers(path, mask.crs_wkt, {layer});
    return kept;
}

std::vector<Polygon> mask_polygons(const Raster& mask) {
    std::vector<std::int32_t> label(mask.z.size());
    for (std::size_t k = 0; k < label.size(); ++k) label[k] = std::isfinite(mask.z[k]) && mask.z[k] > 0.5 ? 1 : 0;
    const Polygonized regions(mask, label, mask.source.empty() ? std::string("mask") : mask.source);
    Feature all;
    regions.layer->ResetReading();
    for (OGRFeature* f = regions.layer->GetNextFeature(); f; f = regions.layer->GetNextFeature()) {
        collect(f->GetGeometryRef(), all);
        OGRFeature::DestroyFeature(f);
    }
    return all.polygons;
}

}  // namespace debrisflow
