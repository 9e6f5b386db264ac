#include "debrisflow/reporting/results_hdf5.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <hdf5.h>

#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/run_files.hpp"

namespace debrisflow {

namespace {

// Closes an HDF5 handle at scope exit.
struct H5Handle {
    hid_t id;
    herr_t (*close)(hid_t);
    H5Handle(hid_t i, herr_t (*c)(hid_t), const std::string& what) : id(i), close(c) {
        if (id < 0) throw std::runtime_error("HDF5: cannot " + what);
    }
    ~H5Handle() { close(id); }
    H5Handle(const H5Handle&) = delete;
    H5Handle& operator=(const H5Handle&) = delete;
};

// A dataset of doubles, deflate-compressed in chunks (a chunk: the whole of a series, up to 256
// rows of a map).
void write_dataset(hid_t parent, const std::string& name, const std::vector<double>& v, const std::vector<hsize_t>& dims) {
    H5Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose, "create a dataspace");
    H5Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create dataset properties");
    if (!v.empty()) {
        std::vector<hsize_t> chunk = dims;
        if (chunk.size() == 2) chunk[0] = std::min<hsize_t>(chunk[0], 256);
        H5Pset_chunk(props.id, static_cast<int>(chunk.size()), chunk.data());
        H5Pset_deflate(props.id, 4);
    }
    H5Handle set(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT, props.id, H5P_DEFAULT),
                 H5Dclose, "create dataset " + name);
    if (H5Dwrite(set.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
        throw std::runtime_error("HDF5: cannot write dataset " + name);
}

void write_string_attribute(hid_t obj, const std::string& name, const std::string& text) {
    H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy a string type");
    if (H5Tset_size(type.id, text.empty() ? 1 : text.size()) < 0 || H5Tset_strpad(type.id, H5T_STR_NULLPAD) < 0)
        throw std::runtime_error("HDF5: cannot make a string type for " + name);
    H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a dataspace");
    H5Handle attr(H5Acreate2(obj, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                  "create attribute " + name);
    if (H5Awrite(attr.id, type.id, text.empty() ? "" : text.c_str()) < 0) throw std::runtime_error("HDF5: cannot write attribute " + name);
}

// HDF5's automatic error stacks off while the writer runs (its failures become one message).
struct QuietHdf5 {
    H5E_auto2_t func = nullptr;
    void* data = nullptr;
    QuietHdf5() {
        H5Eget_auto2(H5E_DEFAULT, &func, &data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

}  // namespace

void write_run_hdf5(const std::string& path, const std::vector<Series>& series,
                    const std::vector<std::pair<std::string, Raster>>& maps, const std::string& summary_json) {
    // The file is built in memory (the core driver, no backing store) and put on disk by the one
    // atomic writer: HDF5 never writes to the disk itself, so a full disk cannot leave it with a
    // half-closed file (which crashed the library at exit) nor a broken run.h5.
    const QuietHdf5 quiet;
    std::string image;
    {
        H5Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create file access properties");
        if (H5Pset_fapl_core(fapl.id, 1 << 20, 0) < 0) throw std::runtime_error("HDF5: cannot select the in-memory driver");
        H5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id), H5Fclose, "create " + path + " in memory");
        H5Handle root(H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose, "open /");
        write_string_attribute(root.id, "summary", summary_json);
        H5Handle sg(H5Gcreate2(file.id, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "create /series");
        for (const Series& s : series) {
            H5Handle g(H5Gcreate2(sg.id, s.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                       "create /series/" + s.name);
            for (std::size_t k = 0; k < s.columns.size(); ++k)
                write_dataset(g.id, s.columns[k], s.column(k), {static_cast<hsize_t>(s.rows.size())});
        }
        H5Handle mg(H5Gcreate2(file.id, "maps", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "create /maps");
        for (const auto& [name, r] : maps) {
            write_dataset(mg.id, name, r.z, {static_cast<hsize_t>(r.ny), static_cast<hsize_t>(r.nx)});
            H5Handle set(H5Dopen2(mg.id, name.c_str(), H5P_DEFAULT), H5Dclose, "open /maps/" + name);
            const double gt[6] = {r.x0, r.dx, 0.0, r.y0, 0.0, -r.dy};
            const hsize_t six = 6;
            H5Handle space(H5Screate_simple(1, &six, nullptr), H5Sclose, "create a dataspace");
            H5Handle attr(H5Acreate2(set.id, "geotransform", H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT),
                          H5Aclose, "create attribute geotransform");
            if (H5Awrite(attr.id, H5T_NATIVE_DOUBLE, gt) < 0) throw std::runtime_error("HDF5: cannot write the geotransform of " + name);
            write_string_attribute(set.id, "crs_wkt", r.crs_wkt);
            // what a reader needs besides the numbers: the unit and what marks "no value"
            const MapFile* f = map_file(name);
            write_string_attribute(set.id, "units", f ? (f->unit.empty() ? std::string("class") : f->unit) : std::string());
            write_string_attribute(set.id, "description", f ? f->description : name);
            // as the GeoTIFF's nodata: outside the area, and where its description says (never reached, ...)
            write_string_attribute(set.id, "nodata",
                                   f && f->nodata_where_dry ? "NaN (outside the area of interest, or never reached)"
                                   : f && !f->classes.empty() ? "NaN (outside the area of interest); 0: none (the GeoTIFF's nodata)"
                                                              : "NaN (outside the area of interest)");
        }
        if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5: cannot finish " + path);
        const ssize_t n = H5Fget_file_image(file.id, nullptr, 0);
        if (n <= 0) throw std::runtime_error("HDF5: cannot take the image of " + path);
        image.resize(static_cast<std::size_t>(n));
        if (H5Fget_file_image(file.id, image.data(), image.size()) != n)
            throw std::runtime_error("HDF5: cannot take the image of " + path);
    }
    write_file_atomic(path, image);
}

std::vector<double> read_hdf5_dataset(const std::string& path, const std::string& dataset) {
    const QuietHdf5 quiet;
    H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
    H5Handle set(H5Dopen2(file.id, dataset.c_str(), H5P_DEFAULT), H5Dclose, "open " + dataset + " in " + path);
    H5Handle space(H5Dget_space(set.id), H5Sclose, "read the dataspace of " + dataset);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id);
    std::vector<double> v(static_cast<std::size_t>(n));
    if (n > 0 && H5Dread(set.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
        throw std::runtime_error("HDF5: cannot read " + dataset + " in " + path);
    return v;
}

std::string read_hdf5_string_attribute(const std::string& path, const std::string& object, const std::string& name) {
    const QuietHdf5 quiet;
    H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
    H5Handle attr(H5Aopen_by_name(file.id, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                  "open attribute " + name + " of " + object + " in " + path);
    H5Handle type(H5Aget_type(attr.id), H5Tclose, "read the type of " + name);
    if (H5Tis_variable_str(type.id) != 0) throw std::runtime_error("HDF5: attribute " + name + " in " + path + " is not a fixed-length string");
    std::string text(H5Tget_size(type.id), '\0');
    if (H5Aread(attr.id, type.id, text.data()) < 0) throw std::runtime_error("HDF5: cannot read attribute " + name + " in " + path);
    while (!text.empty() && text.back() == '\0') text.pop_back();
    return text;
}

}  // namespace debrisflow
